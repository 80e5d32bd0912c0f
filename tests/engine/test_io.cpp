// Data and model I/O: exact round trips, and every bad-input case giving an InvalidInput that says where.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include <matio.h>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "invalid_input.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/mat_file.hpp"
#include "io/model_file.hpp"

using namespace ambstudio;
using namespace ambstudio::io;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("ambstudio_io_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

TimeSeries random_series(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  TimeSeries ts;
  ts.names = {"u1", "y_1", "current3"};
  ts.units = {"V", "m", "A"};
  ts.values = Eigen::MatrixXd::NullaryExpr(n, 3, [&] { return g(rng) * 1e-4; });
  ts.sample_rate_hz = 71428.0;
  return ts;
}

const auto& error_of = ambstudio::testing::invalid_input_message;

void write_raw(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST(Csv, RoundTripIsBitExact) {
  TempDir d;
  const TimeSeries ts = random_series(500, 1);
  write_csv(d.file("a.csv"), ts);
  const TimeSeries back = read_csv(d.file("a.csv"));
  EXPECT_EQ(back.names, ts.names);
  EXPECT_EQ(back.units, ts.units);
  EXPECT_TRUE(back.values == ts.values);  // bitwise
  EXPECT_NEAR(back.sample_rate_hz, ts.sample_rate_hz, 1e-6 * ts.sample_rate_hz);
}

TEST(Csv, CommentsRateAndMissingColumn) {
  const auto ts = parse_csv("# a comment\n\nx, y\n1,2\n3,4\n", "mem.csv", {.rate_hz = 100.0});
  EXPECT_EQ(ts.samples(), 2);
  EXPECT_EQ(ts.sample_rate_hz, 100.0);
  EXPECT_EQ(ts.signal("y")(1), 4.0);
  EXPECT_NE(error_of([&] { ts.signal("z"); }).find("available: x, y"), std::string::npos);
}

TEST(Csv, EveryBadInputNamesTheProblem) {
  struct Case {
    std::string text, expected;
  } cases[] = {
      {"", "empty file"},
      {"# only a comment\n", "empty file"},
      {"x,y\n", "no data rows"},
      {"x,y\n1,2\n3\n", "mem.csv:3:1: row has 1 fields, expected 2"},
      {"x,y\n1,2\n3,abc\n", "mem.csv:3:3: column 'y': 'abc' is not a number"},
      {"x,y\n1,2\n3,4.5.6\n", "is not a number"},
      {"x,y\n1,nan\n", "NaN or Inf"},
      {"x,y\n1,inf\n", "NaN or Inf"},
      {"1,2\n3,4\n", "header row expected"},
      {"x,x\n1,2\n", "duplicate column name 'x'"},
      {"x,,z\n1,2,3\n", "empty column name"},
      {"t,x\n0,1\n0.1,2\n0.3,3\n", "not uniformly sampled"},
      {"x\n1\n2\n", "give the sampling rate"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of([&] { parse_csv(c.text, "mem.csv"); });
    EXPECT_NE(e.find(c.expected), std::string::npos) << "input: " << c.text << "\nerror: " << e;
  }
  EXPECT_NE(error_of([] { read_csv("/nonexistent/file.csv"); }).find("cannot open"), std::string::npos);
}

TEST(Csv, RealMeasuredSilverboxReads) {
  // Silverbox (Wigren & Schoukens), ../shared/data: 131,072 samples of V1, V2; README gives σ(V2) ≈ 54 mV.
  const std::string path = std::string(AMBSTUDIO_SHARED_DATA) + "/silverbox/SNLS80mV.csv";
  if (!fs::exists(path)) GTEST_SKIP() << "shared data not present: " << path;
  const TimeSeries ts = read_csv(path, {.rate_hz = 1e7 / 16384.0});
  EXPECT_EQ(ts.samples(), 131072);
  const Eigen::VectorXd v2 = ts.signal("V2");
  const double sd = std::sqrt((v2.array() - v2.mean()).square().sum() / (v2.size() - 1));
  EXPECT_NEAR(sd, 0.054, 0.005);
}

TEST(Mat, RoundTripV5AndV73) {
  TempDir d;
  const TimeSeries ts = random_series(300, 2);
  for (auto v : {MatVersion::V5, MatVersion::V73}) {
    const std::string f = d.file(v == MatVersion::V5 ? "a5.mat" : "a73.mat");
    write_mat(f, ts, v);
    const TimeSeries back = read_mat(f);
    ASSERT_EQ(back.names.size(), ts.names.size());  // v7.3 (HDF5) lists variables alphabetically
    for (const auto& n : ts.names) {
      EXPECT_TRUE(back.signal(n) == ts.signal(n)) << n;
      EXPECT_EQ(back.unit(n), ts.unit(n)) << n;
    }
    EXPECT_NEAR(back.sample_rate_hz, ts.sample_rate_hz, 1e-6 * ts.sample_rate_hz);
  }
}

TEST(Units, PartlyKnownUnitsRoundTripAndMismatchedCountsAreRefused) {
  TempDir d;
  TimeSeries ts = random_series(20, 7);
  ts.units = {"V", "", "A"};  // y_1's unit not known
  for (const char* name : {"u.csv", "u.mat"}) {
    write_time_series(d.file(name), ts);
    const TimeSeries back = read_time_series(d.file(name));
    EXPECT_EQ(back.unit("u1"), "V") << name;
    EXPECT_EQ(back.unit("y_1"), "") << name;
    EXPECT_EQ(back.unit("current3"), "A") << name;
  }
  ts.units = {"V"};
  EXPECT_NE(error_of([&] { write_csv(d.file("bad.csv"), ts); }).find("1 units for 3 signals"), std::string::npos);
  EXPECT_FALSE(fs::exists(d.file("bad.csv")));
  // A units comment that does not match the header is refused with its line.
  write_raw(d.file("c.csv"), "# units: s,m\nt,a,b\n0,1,2\n1,3,4\n");
  EXPECT_NE(error_of([&] { read_csv(d.file("c.csv")); }).find("c.csv:1"), std::string::npos);
  write_raw(d.file("after.csv"), "t,a\n# units: s,m\n0,1\n1,3\n");
  EXPECT_NE(error_of([&] { read_csv(d.file("after.csv")); }).find("before the header"), std::string::npos);
  write_raw(d.file("micro.csv"), "# units: s,\u00b5m\nt,a\n0,1\n1,3\n");
  EXPECT_NE(error_of([&] { read_csv(d.file("micro.csv")); }).find("ASCII"), std::string::npos);
  // Without units, files read as before: no unit known.
  write_raw(d.file("plain.csv"), "t,a\n0,1\n1,3\n");
  EXPECT_TRUE(read_csv(d.file("plain.csv")).units.empty());
}

TEST(Mat, BadInputs) {
  TempDir d;
  write_raw(d.file("junk.mat"), "this is not a mat file");
  EXPECT_NE(error_of([&] { read_mat(d.file("junk.mat")); }).find("cannot open"), std::string::npos);
  TimeSeries ts = random_series(10, 3);
  ts.names[0] = "1bad name";
  EXPECT_NE(error_of([&] { write_mat(d.file("b.mat"), ts); }).find("not a valid MATLAB variable name"), std::string::npos);
  EXPECT_FALSE(fs::exists(d.file("b.mat")));
}

// Second method: a record streamed in chunks (the last one partial) reads back as write_mat's whole record.
TEST(Mat, StreamedRecordReadsBackWhole) {
  TempDir d;
  const TimeSeries ts = random_series(1000, 5);
  const std::string f = d.file("stream.mat");
  {
    MatStreamWriter w(f, ts, 300);  // chunks of 300, 300, 300, 100 (ts's rows are not written: only its layout)
    for (Eigen::Index r = 0; r < ts.samples(); ++r) {
      const Eigen::RowVectorXd row = ts.values.row(r);
      w.write(row.data());
      if (r == 500) {
        EXPECT_FALSE(fs::exists(f));  // nothing at the destination until finish()
      }
    }
    w.finish();
  }
  const TimeSeries back = read_mat(f);
  ASSERT_EQ(back.samples(), ts.samples());
  for (const auto& n : ts.names) {
    EXPECT_TRUE(back.signal(n) == ts.signal(n)) << n;
    EXPECT_EQ(back.unit(n), ts.unit(n)) << n;
  }
  EXPECT_NEAR(back.sample_rate_hz, ts.sample_rate_hz, 1e-6 * ts.sample_rate_hz);
}

TEST(Mat, StreamedBadInputsLeaveNoFile) {
  TempDir d;
  const std::string f = d.file("bad.mat");
  EXPECT_NE(error_of([&] { MatStreamWriter(f, layout_of({"ok", "not ok"}, {}, 1000)); }).find("not a valid MATLAB variable name"),
            std::string::npos);
  EXPECT_NE(error_of([&] { MatStreamWriter(d.file("missing/dir.mat"), layout_of({"a"}, {}, 1000)); }).find("does not exist"),
            std::string::npos);
  {
    MatStreamWriter w(f, layout_of({"a", "b"}, {"m", "A"}, 1000));
    const double good[2] = {1, 2}, bad[2] = {1, std::nan("")};
    w.write(good);
    EXPECT_NE(error_of([&] { w.write(bad); }).find("row 2, 'b'"), std::string::npos);
  }  // abandoned without finish()
  EXPECT_FALSE(fs::exists(f));
  EXPECT_TRUE(fs::is_empty(d.path));  // and its temporary is gone
}

TEST(Mat, RealMeasuredDaisyFlexibleStructure) {
  // DaISy flexible structure (SLICOT), ../shared/data README: 8523 samples, 2 inputs + 28 outputs, stored as
  // one 8523 × 30 matrix variable, Ts = 1/1024 s.
  const std::string path = std::string(AMBSTUDIO_SHARED_DATA) + "/daisy/flexible_structure_dat.mat";
  if (!fs::exists(path)) GTEST_SKIP() << "shared data not present: " << path;
  const TimeSeries ts = read_mat(path, {.rate_hz = 1024.0});
  EXPECT_EQ(ts.samples(), 8523);
  ASSERT_EQ(ts.values.cols(), 30);
  EXPECT_EQ(ts.names.front(), "flexible_structure_dat_1");
  EXPECT_EQ(ts.sample_rate_hz, 1024.0);
}

TEST(Mat, RealMeasuredMaglevNonUniformSamplingIsRefusedWithItsSpread) {
  // Maglev test bed (labcontrol-data/MagLev), ../shared/data README: column 1 is time with mean step
  // ≈ 20.6 ms and s.d. ≈ 10 ms — non-uniform sampling that LTI tools must not silently accept.
  const std::string path = std::string(AMBSTUDIO_SHARED_DATA) + "/maglev_upc/Classic_PID.mat";
  if (!fs::exists(path)) GTEST_SKIP() << "shared data not present: " << path;
  const std::string e = error_of([&] { read_mat(path, {.time_column = "Aclas_1"}); });
  EXPECT_NE(e.find("not uniformly sampled"), std::string::npos) << e;
  EXPECT_NE(e.find("Aclas_1"), std::string::npos) << e;
  EXPECT_NE(e.find("resample"), std::string::npos) << e;
  // Without naming the time column, the rate is required.
  EXPECT_NE(error_of([&] { read_mat(path); }).find("give the sampling rate"), std::string::npos);
}

TEST(Mat, MismatchedLengthsNameTheVariable) {
  TempDir d;
  const std::string f = d.file("ragged.mat");
  mat_t* mat = Mat_CreateVer(f.c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(mat, nullptr);
  double a[5] = {1, 2, 3, 4, 5}, b[4] = {1, 2, 3, 4};
  size_t da[2] = {5, 1}, db[2] = {4, 1};
  matvar_t* va = Mat_VarCreate("a", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, da, a, 0);
  matvar_t* vb = Mat_VarCreate("b", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, db, b, 0);
  Mat_VarWrite(mat, va, MAT_COMPRESSION_NONE);
  Mat_VarWrite(mat, vb, MAT_COMPRESSION_NONE);
  Mat_VarFree(va), Mat_VarFree(vb), Mat_Close(mat);
  const std::string e = error_of([&] { read_mat(f, {.rate_hz = 10}); });
  EXPECT_NE(e.find("variable 'b'"), std::string::npos) << e;
  EXPECT_NE(e.find("4 samples, expected 5"), std::string::npos) << e;
}

TEST(ModelFile, RoundTripIsBitExact) {
  TempDir d;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  auto rnd = [&](int r, int c) { return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return u(rng) * 1e-7 / 3.0; })); };
  lti::StateSpace s(rnd(5, 5), rnd(5, 2), rnd(3, 5), rnd(3, 2), 1.4e-5);
  s.set_inputs({{"ix", "A"}, {"iy", "A"}});
  s.meta["method"] = "n4sid";
  write_model(d.file("m.json"), s);
  const lti::StateSpace b = read_model(d.file("m.json"));
  EXPECT_TRUE(b.A() == s.A() && b.B() == s.B() && b.C() == s.C() && b.D() == s.D());
  EXPECT_EQ(b.Ts(), s.Ts());
  EXPECT_EQ(b.inputs(), s.inputs());
  EXPECT_EQ(b.meta.at("method"), "n4sid");
  // A static gain (no states) keeps its dimensions.
  const auto g = parse_model(R"({"kind":"state_space","Ts":0,"A":[],"B":[],"C":[],"D":[[1,2],[3,4]]})", "g.json");
  EXPECT_EQ(g.num_inputs(), 2);
  EXPECT_EQ(g.num_outputs(), 2);
}

TEST(ModelFile, BadInputsNameTheField) {
  struct Case {
    std::string text, expected;
  } cases[] = {
      {"{not json", "not valid JSON"},
      {"[]", "expected a JSON object"},
      {R"({"kind":"tf"})", "field 'kind'"},
      {R"({"kind":"state_space","A":[[1]],"B":[[1]],"C":[[1]]})", "field 'D': is missing"},
      {R"({"kind":"state_space","A":[[1,2],[3]],"B":[[1],[1]],"C":[[1,1]],"D":[[0]]})", "field 'A' row 2"},
      {R"({"kind":"state_space","A":[[1]],"B":[[1],[2]],"C":[[1]],"D":[[0]]})", "field 'B'"},
      {R"({"kind":"state_space","A":[[1]],"B":[[1]],"C":[[1]],"D":[[null]]})", "field 'D' row 1"},
      {R"({"kind":"state_space","A":[["x"]],"B":[[1]],"C":[[1]],"D":[[0]]})", "is not a number"},
      {R"({"kind":"state_space","Ts":-1,"A":[[1]],"B":[[1]],"C":[[1]],"D":[[0]]})", "field 'Ts'"},
      {R"({"kind":"state_space","A":[[1]],"B":[[1]],"C":[[1]],"D":[[0]],"inputs":["a","b"]})", "field 'B'"},
      {R"({"kind":5})", "field 'kind'"},
      {R"({"kind":"state_space","format":"1","A":[],"B":[],"C":[],"D":[[0]]})", "field 'format'"},
      {R"({"kind":"state_space","A":[[1e400]]})", "out of range"},
      {"{\"kind\":\"state_space\",\"meta\":{\"name\":\"\xff\"}}", "not valid JSON"},  // ill-formed UTF-8
      {std::string(100000, '[') + std::string(100000, ']'), "nested deeper than 64 levels"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of([&] { parse_model(c.text, "m.json"); });
    EXPECT_NE(e.find(c.expected), std::string::npos) << "input: " << c.text << "\nerror: " << e;
  }
}

TEST(AtomicFile, FailedWriteLeavesNothingBehind) {
  TempDir d;
  const std::string f = d.file("out.txt");
  write_text_atomically(f, "old");
  EXPECT_THROW(write_atomically(f, [](const std::string& tmp) {
                 std::ofstream(tmp) << "half";
                 throw InvalidInput("simulated failure");
               }),
               InvalidInput);
  EXPECT_EQ(read_text_file(f), "old");
  int files = 0;
  for (auto& e : fs::directory_iterator(d.path)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);  // no temporary left
  EXPECT_THROW(write_text_atomically("/nonexistent_dir/x.txt", "a"), InvalidInput);
}

// Replacing a device, FIFO or directory by rename would destroy it (as root, /dev/null); reading a FIFO
// would block. Both are refused, naming the file, and the special file stays as it was.
TEST(AtomicFile, NonRegularDestinationsAndSourcesAreRefusedAndLeftAlone) {
  TempDir d;
  const std::string fifo = d.file("pipe.csv");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(error_of([&] { write_text_atomically(fifo, "x"); }).find("pipe.csv: exists and is not a regular file"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_text_file(fifo); }).find("pipe.csv: not a regular file"), std::string::npos);
  EXPECT_NE(error_of([&] { read_csv(fifo); }).find("not a regular file"), std::string::npos);
  EXPECT_NE(error_of([&] { write_text_atomically(d.path.string(), "x"); }).find("not a regular file"), std::string::npos);
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(std::distance(fs::directory_iterator(d.path), fs::directory_iterator()), 1);  // the FIFO alone
}

// What a SIGINT/SIGTERM handler calls: every temporary still open is removed; finished files stay.
TEST(AtomicFile, OpenTemporariesAreRemovedOnRequestAndFinishedOnesAreForgotten) {
  TempDir d;
  const std::string done = d.file("done.txt");
  write_text_atomically(done, "complete");
  const std::string open = temporary_path_beside(d.file("open.txt"));
  write_raw(open, "half");
  ASSERT_TRUE(fs::exists(open));
  remove_open_temporaries();
  EXPECT_FALSE(fs::exists(open));
  EXPECT_EQ(read_text_file(done), "complete");
  discard_temporary(open);
}

// A spreadsheet's UTF-8 byte-order mark is not part of the first column's name.
TEST(Csv, ByteOrderMarkIsSkipped) {
  const TimeSeries ts = parse_csv("\xEF\xBB\xBFt,x\n0,1\n0.5,2\n", "bom.csv");
  ASSERT_EQ(ts.names, std::vector<std::string>{"x"});
  EXPECT_DOUBLE_EQ(ts.sample_rate_hz, 2.0);
}

// RFC 3629's well-formed sequences (its table in section 4): the boundaries of each length, overlong
// forms, surrogates and code points beyond U+10FFFF. Column names that are not UTF-8 are refused.
TEST(Text, Utf8ValidityFollowsRfc3629) {
  for (const char* good : {"", "x_1", "\xC2\xB5m", "\xE2\x80\xA6", "\xEF\xBF\xBD", "\xF0\x9F\x98\x80", "\xF4\x8F\xBF\xBF"})
    EXPECT_TRUE(is_valid_utf8(good)) << good;
  for (const char* bad : {"\xff", "\x80", "\xC0\xAF", "\xE0\x80\xAF", "\xED\xA0\x80", "\xE2\x82", "\xF4\x90\x80\x80",
                          "a\xC2"})
    EXPECT_FALSE(is_valid_utf8(bad)) << bad;
  EXPECT_NE(error_of([] { parse_csv("t,x\xff\n0,1\n1,2\n", "names.csv"); }).find("names.csv:1:3: the column name is not UTF-8"),
            std::string::npos);
}
