// GoogleTest main for the Qt suites: a QApplication on the offscreen platform (no display needed).
// Application data goes to Qt's test locations; settings go to a folder of this process alone (ctest runs
// test processes two at a time, and one's clearing of a shared file raced another's dialog), and every test
// starts with empty settings, so that what one test's dialog remembers cannot change another test.
#include <gtest/gtest.h>

#include <QApplication>
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>

namespace {
class FreshSettings : public ::testing::EmptyTestEventListener {
  void OnTestStart(const ::testing::TestInfo&) override { QSettings().clear(); }
};
}  // namespace

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  qputenv("AMBSTUDIO_NO_PROMPTS", "1");
  QStandardPaths::setTestModeEnabled(true);
  const QTemporaryDir settings_dir;  // removed when the process ends
  for (QSettings::Format f : {QSettings::NativeFormat, QSettings::IniFormat})
    QSettings::setPath(f, QSettings::UserScope, settings_dir.path());
  QApplication app(argc, argv);
  QApplication::setOrganizationName("AMB Studio tests");
  QApplication::setApplicationName("qt_tests");
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::UnitTest::GetInstance()->listeners().Append(new FreshSettings);
  return RUN_ALL_TESTS();
}
