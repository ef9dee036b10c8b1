// Reading states from a CSV file (pwa/state_parse.h): no line is ever dropped silently.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/errors.h"
#include "pwa/state_parse.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;

class StateCsv : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("plcbc_state_csv_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& text) {
    const std::string p = (dir_ / ("f" + std::to_string(n_++) + ".csv")).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::vector<Eigen::VectorXd> read(const std::string& path, int n = 2) {
    StateCsvReader reader(path, n);
    std::vector<Eigen::VectorXd> out;
    Eigen::VectorXd x;
    while (reader.next(x)) out.push_back(x);
    return out;
  }
  // The InputError message of reading `text`, or "" if it reads.
  std::string error_of(const std::string& text, int n = 2) {
    try {
      read(file(text), n);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
  int n_ = 0;
};

TEST_F(StateCsv, ReadsStatesAHeaderOfNamesAndSkipsBlankLines) {
  const auto xs = read(file("x1, x_2\r\n1,2\n\n  3 ,\t4\n-inf,5e-1\n"));
  ASSERT_EQ(xs.size(), 3u);
  EXPECT_EQ(xs[0], Eigen::Vector2d(1, 2));
  EXPECT_EQ(xs[1], Eigen::Vector2d(3, 4));
  EXPECT_EQ(xs[2](0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(read(file("\xEF\xBB\xBF" "1,2\n")).size(), 1u) << "a UTF-8 byte-order mark is ignored";
  EXPECT_EQ(read(file("\xEF\xBB\xBF" "a,b\n1,2\n")).size(), 1u);
  EXPECT_EQ(read(file("1,2")).size(), 1u) << "a last line without newline";
}

TEST_F(StateCsv, AFirstLineThatIsNeitherNamesNorNumbersIsAnError) {
  // Each of these first lines was once taken for a header and dropped (one answer fewer).
  for (const char* first : {"1.0,2.o", "l.5,2", "1\t2", "\"1\",\"2\"", "x1;x2", "inf,nan"}) {
    const std::string e = error_of(std::string(first) + "\n3,4\n");
    EXPECT_NE(e.find(":1:"), std::string::npos) << first << " -> '" << e << "'";
  }
  EXPECT_NE(error_of("a,b,c\n1,2\n").find("header names 3 columns"), std::string::npos);
  EXPECT_NE(error_of("1,2\nx,y\n").find(":2:"), std::string::npos) << "names only on line 1";
}

TEST_F(StateCsv, RefusesWhatIsNotARegularFileAndOverlongLines) {
  EXPECT_THROW(StateCsvReader("/dev/zero", 2), InputError);
  const std::string fifo = (dir_ / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(StateCsvReader(fifo, 2), InputError);  // would block, not hang
  EXPECT_THROW(StateCsvReader((dir_ / "missing.csv").string(), 2), InputError);
  EXPECT_NE(error_of(std::string(StateCsvReader::kMaxLineBytes + 10, '1') + "\n").find("longer than"),
            std::string::npos);
}

TEST_F(StateCsv, AReadErrorIsAnInputErrorNamingTheFile) {
  // /proc/self/mem is a regular file whose reads at offset 0 fail with EIO.
  StateCsvReader reader("/proc/self/mem", 2);
  Eigen::VectorXd x;
  try {
    reader.next(x);
    FAIL() << "read succeeded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/self/mem: cannot read"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace plcbc
