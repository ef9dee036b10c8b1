#include "pwa/law_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/errors.h"
#include "pwa/synthetic_laws.h"

namespace plcbc {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("plcbc_pwa_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Bitwise equality (so -0.0 vs 0.0 or one ulp would fail).
bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// Expects `f` to throw InputError whose message contains every string of `parts`.
template <class F>
void expect_input_error(F f, std::initializer_list<std::string> parts) {
  try {
    f();
    FAIL() << "no InputError thrown";
  } catch (const InputError& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << "message '" << e.what() << "' lacks '" << p << "'";
  }
}

// save -> load through a file named *<ext> (".json" or ".bin": the two formats).
void expect_bit_exact_round_trip(const std::string& ext) {
  PwaLaw law = synthetic::kuhn_law(3, 2, 7);  // random doubles with full mantissas
  law.problem.mpc()->x_min(1) = -std::numeric_limits<double>::infinity();
  law.problem.mpc()->c(0) = 0.1 + 1e-17;
  law.regions[0].g(0) = 1.0 / 3.0;
  law.regions[1].F(0, 0) = 5e-324;  // denormal
  law.info.status = MpqpStatus::TimeLimit;
  law.info.solve_time_s = 1.25;
  law.info.n_lps = 12345;
  law.info.threads = 2;
  law.info.n_ldps = 678;
  law.info.algorithm = MpqpAlgorithm::Reference;
  const std::string path = temp_path("roundtrip" + ext);
  save_law(law, path);
  const PwaLaw back = load_law(path);
  std::remove(path.c_str());

  EXPECT_EQ(back.problem.mpc()->name, law.problem.mpc()->name);
  EXPECT_TRUE(same_bits(back.problem.mpc()->A, law.problem.mpc()->A));
  EXPECT_TRUE(same_bits(back.problem.mpc()->c, law.problem.mpc()->c));
  EXPECT_TRUE(same_bits(back.problem.mpc()->P, law.problem.mpc()->P));
  EXPECT_TRUE(same_bits(back.problem.mpc()->x_min, law.problem.mpc()->x_min));
  EXPECT_TRUE(std::isinf(back.problem.mpc()->x_max(0)) && back.problem.mpc()->x_max(0) > 0);
  EXPECT_TRUE(same_bits(back.problem.mpc()->theta_max, law.problem.mpc()->theta_max));
  EXPECT_EQ(back.problem.mpc()->horizon, law.problem.mpc()->horizon);
  EXPECT_EQ(back.problem.mpc()->terminal, law.problem.mpc()->terminal);
  ASSERT_EQ(back.regions.size(), law.regions.size());
  for (std::size_t r = 0; r < law.regions.size(); ++r) {
    EXPECT_TRUE(same_bits(back.regions[r].H, law.regions[r].H)) << r;
    EXPECT_TRUE(same_bits(back.regions[r].k, law.regions[r].k)) << r;
    EXPECT_TRUE(same_bits(back.regions[r].F, law.regions[r].F)) << r;
    EXPECT_TRUE(same_bits(back.regions[r].g, law.regions[r].g)) << r;
    EXPECT_TRUE(same_bits(back.regions[r].chebyshev_center, law.regions[r].chebyshev_center));
    EXPECT_EQ(back.regions[r].chebyshev_radius, law.regions[r].chebyshev_radius);
    EXPECT_EQ(back.regions[r].active_set, law.regions[r].active_set);
  }
  EXPECT_EQ(back.info.status, MpqpStatus::TimeLimit);
  EXPECT_EQ(back.info.n_lps, 12345u);
  EXPECT_EQ(back.info.threads, 2);
  EXPECT_EQ(back.info.solve_time_s, 1.25);
  EXPECT_EQ(back.info.n_ldps, 678u);
  EXPECT_EQ(back.info.algorithm, MpqpAlgorithm::Reference);
}

TEST(LawIo, RoundTripIsBitExactIncludingInfinities) { expect_bit_exact_round_trip(".json"); }
TEST(LawIo, BinaryRoundTripIsBitExactIncludingInfinities) { expect_bit_exact_round_trip(".bin"); }

TEST(LawIo, InfinityIsWrittenAsString) {
  const nlohmann::json j = problem_to_json(synthetic::separable_problem(2));
  EXPECT_EQ(j["x_max"][0], "inf");
  EXPECT_EQ(j["x_min"][1], "-inf");
  EXPECT_EQ(j["parameter_box"]["min"][0], -4.0);
}

TEST(LawIo, MissingFileNamesPath) {
  expect_input_error([] { load_law("/nonexistent/dir/law.json"); }, {"/nonexistent/dir/law.json"});
}

TEST(LawIo, MalformedJsonNamesPath) {
  const std::string path = temp_path("malformed.json");
  write_text(path, "{\"format\": \"plcbc-law\", ");
  expect_input_error([&] { load_law(path); }, {path, "malformed JSON"});
  std::remove(path.c_str());
}

TEST(LawIo, ADeeplyNestedFileGivesAShortMessage) {
  // 100,000 open brackets: the field path is 300,000 characters; the message keeps its ends.
  const std::string path = temp_path("nested.json");
  write_text(path, std::string(100000, '['));
  try {
    load_law(path);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("malformed JSON"), std::string::npos);
    EXPECT_LT(what.size(), 1000u) << what.size();
  }
  std::remove(path.c_str());
}

TEST(LawIo, WrongRegionWidthNamesRegionAndField) {
  nlohmann::json j = law_to_json(synthetic::separable_law(3));
  j["regions"][3]["H"] = nlohmann::json::array({{1.0, 0.0}, {0.0, 1.0}});
  j["regions"][3]["k"] = nlohmann::json::array({1.0, 1.0});
  const std::string path = temp_path("narrow.json");
  write_text(path, j.dump());
  expect_input_error([&] { load_law(path); }, {path, "regions[3].H[0]", "expected 3 columns"});
  std::remove(path.c_str());
}

TEST(LawIo, OtherBadFieldsAreNamed) {
  const nlohmann::json good = law_to_json(synthetic::separable_law(2));
  nlohmann::json j = good;
  j["regions"][1]["g"] = nlohmann::json::array({1.0});
  expect_input_error([&] { law_from_json(j, "x.json"); }, {"x.json", "regions[1].g", "expected 2"});
  j = good;
  j["regions"][0].erase("k");
  expect_input_error([&] { law_from_json(j, "x.json"); }, {"missing field 'regions[0].k'"});
  j = good;
  j["problem"]["B"] = nlohmann::json::array({{1.0}});
  expect_input_error([&] { law_from_json(j, "x.json"); }, {"problem.B", "expected 2 rows"});
  j = good;
  j["problem"]["x_max"][0] = "infinity";
  expect_input_error([&] { law_from_json(j, "x.json"); }, {"problem.x_max[0]"});
  j = good;
  j["problem"]["u_max"][0] = nullptr;
  expect_input_error([&] { law_from_json(j, "x.json"); }, {"problem.u_max[0]", "null"});
  j = good;
  j["problem"]["horizont"] = 3;
  expect_input_error([&] { law_from_json(j, "x.json"); }, {"unknown field 'problem.horizont'"});
  j = good;
  j["format"] = "other";
  expect_input_error([&] { law_from_json(j, "x.json"); }, {"field 'format'"});
  j = good;
  j["solver"]["algorithm"] = "simplex";
  expect_input_error([&] { law_from_json(j, "x.json"); }, {"solver.algorithm"});
}

TEST(LawIo, FilesWithoutTheExplorerRecordAreStillRead) {
  // Laws written before "algorithm" and "ldps" joined the solver record.
  nlohmann::json j = law_to_json(synthetic::separable_law(2));
  ASSERT_TRUE(j["solver"].contains("algorithm"));
  j["solver"].erase("algorithm");
  j["solver"].erase("ldps");
  EXPECT_EQ(law_from_json(j, "old.json").regions.size(), synthetic::separable_law(2).regions.size());
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return pos == std::string::npos ? s : s.replace(pos, from.size(), to);
}

TEST(LawIo, DuplicateKeysAreRejectedWithTheirPath) {
  // nlohmann::json keeps the last of two equal keys silently; the law reader refuses them.
  const std::string text = law_to_json(synthetic::separable_law(2)).dump();
  const std::string path = temp_path("dup.json");
  write_text(path, replaced(text, "\"solver\":{", "\"solver\":{\"threads\":7,"));
  expect_input_error([&] { load_law(path); }, {path, "duplicate key 'solver.threads'"});
  write_text(path, text.substr(0, text.size() - 1) + ",\"format\":\"plcbc-law\"}");
  expect_input_error([&] { load_law(path); }, {path, "duplicate key 'format'"});
  write_text(path, text);
  EXPECT_EQ(load_law(path).regions.size(), 9u);
  std::remove(path.c_str());
}

TEST(LawIo, ANumberBeyondTheDoubleRangeNamesFileAndField) {
  nlohmann::json j = law_to_json(synthetic::separable_law(2));
  j["regions"][1]["k"][2] = 12345.5;
  const std::string path = temp_path("overflow.json");
  write_text(path, replaced(j.dump(), "12345.5", "1e400"));
  expect_input_error([&] { load_law(path); }, {path, "field 'regions[1].k[2]'", "1e400"});
  std::remove(path.c_str());
}

TEST(LawIo, SaveIntoMissingDirectoryIsInputError) {
  EXPECT_THROW(save_law(synthetic::separable_law(1), "/nonexistent/dir/law.json"), InputError);
}

}  // namespace
}  // namespace plcbc
