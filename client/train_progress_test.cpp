#include "client/train_progress.h"

#include <gtest/gtest.h>

namespace motion::client {
namespace {

TEST(TrainProgress, ClassifierLineShowsBarEpochAndFigures) {
  motion::v1::TrainProgress p;
  p.set_phase("train");
  p.set_ratio(0.5);
  p.set_epoch(3);
  p.set_epochs(6);
  p.set_eta_s(12);
  (*p.mutable_metrics())["train_loss"] = 0.25;
  (*p.mutable_metrics())["val_accuracy"] = 0.75;
  EXPECT_EQ(train_progress_line(p, false),
            "train [###############...............] epoch 3/6 loss 0.2500 acc 0.000 val 0.750 eta 12s");
}

TEST(TrainProgress, GeneratorLineShowsTheWassersteinEstimate) {
  motion::v1::TrainProgress p;
  p.set_phase("train");
  p.set_ratio(2);  // clamped to a full bar
  p.set_epoch(1);
  p.set_epochs(1);
  (*p.mutable_metrics())["wasserstein"] = 1.5;
  (*p.mutable_metrics())["critic_loss"] = -1;
  (*p.mutable_metrics())["generator_loss"] = 0.5;
  EXPECT_EQ(train_progress_line(p, true),
            "train [##############################] epoch 1/1 W 1.5000 D -1.0000 G 0.5000 eta 0s");
  p.set_phase("data");
  p.set_ratio(0.1);
  EXPECT_EQ(train_progress_line(p, true), "data  [###...........................]  10%");
}

TEST(TrainProgress, FinishedJsonHasTheGateOnlyWhenGated) {
  motion::v1::TrainFinished f;
  f.set_model_name("classifier-weight");
  f.set_published(true);
  f.set_version(7);
  (*f.mutable_metrics())["val_accuracy"] = 0.7;
  nlohmann::json j = train_finished_json(f);
  EXPECT_EQ(j["version"], 7);
  EXPECT_FALSE(j.contains("gate"));
  f.mutable_gate()->set_passed(false);
  f.mutable_gate()->set_reason("candidate 0.60 below serving 0.70");
  j = train_finished_json(f);
  EXPECT_EQ(j["serving"], false);
  EXPECT_EQ(j["gate"]["reason"], "candidate 0.60 below serving 0.70");
}

}  // namespace
}  // namespace motion::client
