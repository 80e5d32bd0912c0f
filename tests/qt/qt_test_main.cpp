// GoogleTest main for the Qt suites: a QApplication on the offscreen platform (no display needed).
// Settings and application data go to Qt's test locations, and every test starts with empty settings, so
// that what one test's dialog remembers cannot change another test.
#include <gtest/gtest.h>

#include <QApplication>
#include <QSettings>
#include <QStandardPaths>

namespace {
class FreshSettings : public ::testing::EmptyTestEventListener {
  void OnTestStart(const ::testing::TestInfo&) override { QSettings().clear(); }
};
}  // namespace

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  qputenv("AMBSTUDIO_NO_PROMPTS", "1");
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  QApplication::setOrganizationName("AMB Studio tests");
  QApplication::setApplicationName("qt_tests");
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::UnitTest::GetInstance()->listeners().Append(new FreshSettings);
  return RUN_ALL_TESTS();
}
