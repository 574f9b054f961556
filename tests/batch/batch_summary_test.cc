// The batch summary: its lines, reading them back with a torn last line, the manifest order, and
// the table per object kind.

#include "pipeline/batch_summary.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using pipeline::BatchItemSummary;
using pipeline::BatchObject;

BatchObject Object(const std::string& kind, int fc, bool top1, std::optional<bool> holds) {
  BatchObject o;
  o.name = "object_1";
  o.kind = kind;
  o.tested = 40;
  o.force_closure = fc;
  o.top1_epsilon = top1 ? 0.25 : 0.0;
  o.top1_force_closure = top1;
  o.seconds = 0.5;
  if (holds) {
    o.truth = BatchObject::Truth{std::string("cylinder_0"), *holds, *holds ? 4 : 0, 5};
  }
  return o;
}

BatchItemSummary Item(int index, std::vector<BatchObject> objects, bool truth = true) {
  BatchItemSummary s;
  s.index = index;
  s.item = "scene_" + std::to_string(index);
  s.input = s.item + "/cloud.pcd";
  if (truth) s.truth = s.item + "/truth.yaml";
  s.objects = std::move(objects);
  s.seconds = 2.0;
  return s;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(BatchSummaryTest, ALineHoldsTheItemItsObjectsAndTheTruthsVerdicts) {
  const auto j = nlohmann::json::parse(pipeline::BatchSummaryLine(
      Item(3, {Object("cylinder", 7, true, true), Object("box", 0, false, false)})));
  EXPECT_EQ(j["index"], 3);
  EXPECT_EQ(j["item"], "scene_3");
  EXPECT_EQ(j["truth"], "scene_3/truth.yaml");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_FALSE(j.contains("message"));
  EXPECT_EQ(j["objects"], 2);
  EXPECT_EQ(j["force_closure"], 7);
  EXPECT_DOUBLE_EQ(j["top1_epsilon"].get<double>(), 0.25);
  EXPECT_EQ(j["top1_hold"], 1);
  EXPECT_EQ(j["per_object"][0]["truth"]["top1_closed_on"], "cylinder_0");
  EXPECT_EQ(j["per_object"][1]["truth"]["top1_holds"], false);

  BatchItemSummary error = Item(4, {}, false);
  error.status = "error";
  error.message = "x.pcd: not a PCD file";
  const auto e = nlohmann::json::parse(pipeline::BatchSummaryLine(error));
  EXPECT_EQ(e["message"], "x.pcd: not a PCD file");
  EXPECT_TRUE(e["truth"].is_null());
  EXPECT_TRUE(e["top1_epsilon"].is_null());
  EXPECT_FALSE(e.contains("top1_hold"));
}

class BatchSummaryFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = fs::temp_directory_path() /
            ("primgrasp_summary_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove(path_);
  }
  void TearDown() override { fs::remove(path_); }
  fs::path path_;
};

TEST_F(BatchSummaryFileTest, ATornLastLineIsCutOffOnRepairAndAnErrorOtherwise) {
  const std::string a = pipeline::BatchSummaryLine(Item(0, {}));
  const std::string b = pipeline::BatchSummaryLine(Item(1, {}));
  std::ofstream(path_) << a << "\n" << b << "\n" << b.substr(0, 20);
  const std::string message = [&] {
    try {
      pipeline::ReadBatchSummary(path_.string(), false);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_EQ(message.rfind(path_.string() + ":3: the last line is not complete", 0), 0u) << message;
  const auto lines = pipeline::ReadBatchSummary(path_.string(), true);
  EXPECT_EQ(lines, (std::vector<std::string>{a, b}));
  EXPECT_EQ(ReadText(path_), a + "\n" + b + "\n");
  EXPECT_TRUE(pipeline::ReadBatchSummary((path_.string() + ".none"), true).empty());
}

TEST_F(BatchSummaryFileTest, ACorruptLineBeforeTheLastNamesTheFileAndLine) {
  std::ofstream(path_) << "{\"index\": 0, \"item\": \"a\", \"status\": \"ok\"}\n{\"index\": -1}\n";
  try {
    pipeline::ReadBatchSummary(path_.string(), true);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              path_.string() + ":2: index: expected a whole number >= 0 (an int)");
  }
  // An index past int's range is refused, not wrapped onto another item's.
  std::ofstream(path_) << "{\"index\": 4294967296, \"item\": \"a\", \"status\": \"ok\"}\n"
                       << "{\"index\": 1, \"item\": \"b\", \"status\": \"ok\"}\n";
  EXPECT_THROW(pipeline::ReadBatchSummary(path_.string(), true), std::runtime_error);
}

TEST(BatchSummaryTest, SortingPutsManifestOrderAndRefusesAnItemListedTwice) {
  const std::string l0 = pipeline::BatchSummaryLine(Item(0, {}));
  const std::string l2 = pipeline::BatchSummaryLine(Item(2, {}));
  const std::string l5 = pipeline::BatchSummaryLine(Item(5, {}));
  EXPECT_EQ(pipeline::SortBatchSummary({l5, l0, l2}, "s"), (std::vector<std::string>{l0, l2, l5}));
  EXPECT_THROW(pipeline::SortBatchSummary({l2, l0, l2}, "s"), std::runtime_error);
}

TEST(BatchSummaryTest, TheTableCountsPerKindAndOverallFromTheLines) {
  BatchItemSummary error = Item(3, {});
  error.status = "error";
  error.message = "bad.pcd: not a PCD file";
  const std::string table = pipeline::BatchTable({
      pipeline::BatchSummaryLine(Item(0, {Object("cylinder", 7, true, true)})),
      pipeline::BatchSummaryLine(
          Item(1, {Object("cylinder", 3, true, false), Object("box", 0, false, false)})),
      pipeline::BatchSummaryLine(Item(2, {Object("box", 2, true, std::nullopt)}, false)),
      pipeline::BatchSummaryLine(error),
  });
  EXPECT_NE(
      table.find("box                         2  1/2 = 50%          0/1 = 0%           0.50 s\n"),
      std::string::npos)
      << table;
  EXPECT_NE(
      table.find("cylinder                    2  2/2 = 100%         1/2 = 50%          0.50 s\n"),
      std::string::npos)
      << table;
  EXPECT_NE(
      table.find("all                         4  3/4 = 75%          1/3 = 33%          0.50 s\n"),
      std::string::npos)
      << table;
  EXPECT_NE(table.find("items 4: 3 ok, 1 error; time per item 2.00 s, total 8.00 s\n"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("  scene_3: bad.pcd: not a PCD file\n"), std::string::npos) << table;
}

}  // namespace
