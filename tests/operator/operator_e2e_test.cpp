// End to end: the real operator app (OperatorApp: DdsRobotLink + OperatorFeeds, the window,
// the controller) starts the real pats-sim and pats-executor on a private loopback domain and
// is driven by QTest taps on the scene view and clicks on the panel's buttons:
// select → grasp point → confirm → place target → confirm → done. Asserted on the app's state
// (workflow states, link counters, what the panel shows) and on the simulator's ground truth
// (pats-sim --truth-json, refreshed with SIGUSR1): the object is held after the pick and lies
// at the tapped table spot, released, after the place.
#include <gtest/gtest.h>

#include <QAction>
#include <QTest>
#include <QToolButton>
#include <csignal>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "supervised_child.hpp"
#include "pats/comms/dds_environment.hpp"
#include "operator_app.hpp"
#include "pats/ui/control_panel.hpp"
#include "pats/ui/operator_actions.hpp"
#include "pats/ui/scene_view.hpp"
#include "pats/ui/status_strip.hpp"
#include "pats/ui/theme.hpp"
#include "truth_taps.hpp"

namespace pats::operator_app {
namespace {

namespace fs = std::filesystem;
using session::WorkflowState;

constexpr int kReadyMs = 90'000;
constexpr int kAnswerMs = 60'000;
constexpr int kMotionMs = 120'000;
constexpr double kPlaceToleranceM = 0.06;

class OperatorEndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(PATS_BINARY_DIR) / "operator-e2e" / std::to_string(getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    static const bool themed = ui::applyTheme(*qApp);
    ASSERT_TRUE(themed);
    AppOptions o;
    o.binDir = PATS_BIN_DIR;
    o.scene = "cabinet1";
    o.truthJson = QString::fromStdString((dir_ / "truth.json").string());
    app_ = std::make_unique<OperatorApp>(o);
    app_->window().resize(ui::MainWindow::kDefaultWidth, ui::MainWindow::kDefaultHeight);
    app_->window().show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&app_->window()));
  }
  void TearDown() override {
    if (app_) {
      app_->stopChildren();
      for (SupervisedChild* c : app_->children()) EXPECT_FALSE(c->running()) << c->name().toStdString();
    }
    app_.reset();
  }

  std::string truthPath() const { return (dir_ / "truth.json").string(); }
  ui::OperatorController& c() { return app_->controller(); }
  WorkflowState state() { return c().state(); }
  void tap(cv::Point px) {
    ui::SceneView& view = app_->window().sceneView();
    QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, view.widgetPointOf(px).toPoint());
  }
  void click(QAction* a) {
    QToolButton* b = app_->window().controlPanel().buttonFor(a);
    ASSERT_NE(b, nullptr) << a->text().toStdString();
    ASSERT_TRUE(b->isEnabled()) << a->text().toStdString() << " is disabled in "
                                << session::toString(state());
    QTest::mouseClick(b, Qt::LeftButton);
  }
  bool waitState(std::initializer_list<WorkflowState> states, int ms) {
    return QTest::qWaitFor(
        [&] {
          for (auto s : states)
            if (state() == s) return true;
          return false;
        },
        ms);
  }
  /// Asks pats-sim for a new truth (SIGUSR1) and reads it.
  std::optional<sim::SceneTruth> freshTruth(std::uint64_t after) {
    SupervisedChild* sim = app_->child("pats-sim");
    if (sim == nullptr || !sim->running()) return std::nullopt;
    ::kill(static_cast<pid_t>(sim->pid()), SIGUSR1);
    std::optional<sim::SceneTruth> t;
    const bool fresh = QTest::qWaitFor(
        [&] {
          t = readTruthIfWritten(truthPath());
          return t && t->sequence > after;
        },
        20'000);
    if (!fresh) return std::nullopt;
    return t;
  }

  fs::path dir_;
  std::unique_ptr<OperatorApp> app_;
};

TEST_F(OperatorEndToEnd, SelectGraspConfirmPlaceDone) {
  // Ready: camera frames, cloud preview, a live executor, the simulator's first truth.
  std::optional<sim::SceneTruth> truth;
  ASSERT_TRUE(QTest::qWaitFor(
      [&] {
        if (!truth) truth = readTruthIfWritten(truthPath());
        return truth && c().liveFrame() && c().previewCloud() && app_->link().executorAlive();
      },
      kReadyMs))
      << "camera " << c().liveFrame().has_value() << " cloud " << (c().previewCloud() != nullptr)
      << " executor " << app_->link().executorAlive() << " truth " << truth.has_value();
  ASSERT_FALSE(truth->free_spots.empty());
  std::vector<const sim::VisibleObject*> objects;
  for (const auto& o : truth->objects)
    if (o.visible_pixels >= 400) objects.push_back(&o);
  std::stable_sort(objects.begin(), objects.end(), [](auto* a, auto* b) {
    if (a->upright != b->upright) return a->upright;
    return a->interior.distance_px > b->interior.distance_px;
  });
  ASSERT_FALSE(objects.empty());

  // Select and ask for a grasp, object after object, until the robot proposes one and the pick
  // holds; a pick that fails (the object slipped) is dismissed and the next object tried, as an
  // operator would — at most kMaxPicks executions.
  constexpr int kMaxPicks = 3;
  int picks = 0;
  const sim::VisibleObject* picked = nullptr;
  for (const sim::VisibleObject* o : objects) {
    ASSERT_EQ(state(), WorkflowState::kLive);
    const cv::Point interior = imagePoint(o->interior);
    tap(interior);
    ASSERT_TRUE(waitState({WorkflowState::kSelecting}, kAnswerMs)) << o->name;
    const auto* sel = c().workflow().selection();
    ASSERT_TRUE(sel->contains(interior.x, interior.y));
    // Refine like an operator: "Down" while the selection spills far over the object (the
    // most salient segment at a small object's pixel can be the shelf around it).
    for (int i = 0; i < 8 && sel->area() > 2.0 * static_cast<double>(o->visible_pixels); ++i)
      click(app_->window().actions().down);
    EXPECT_LT(sel->area(), 3.0 * static_cast<double>(o->visible_pixels)) << o->name;
    click(app_->window().actions().graspPoint);
    // The grasp point on the object's face towards the camera (a side grasp inside the cabinet;
    // a tap on its top gives a top grasp, which the board above blocks), when selected.
    const cv::Point grasp = graspPixel(*o);
    tap(sel->contains(grasp.x, grasp.y) ? grasp : interior);
    ASSERT_TRUE(waitState({WorkflowState::kGraspProposalShown, WorkflowState::kGraspRejected},
                          kAnswerMs))
        << o->name << " in " << session::toString(state());
    if (state() == WorkflowState::kGraspRejected) {
      EXPECT_FALSE(app_->window().controlPanel().reasonText().isEmpty());
      click(app_->window().actions().back);  // → selecting
      click(app_->window().actions().back);  // → live
      continue;
    }
    EXPECT_TRUE(c().workflow().proposal()->feasible);
    EXPECT_TRUE(app_->window().controlPanel().planText().startsWith("Planned in"));
    click(app_->window().actions().confirm);
    ASSERT_EQ(state(), WorkflowState::kExecuting);
    ++picks;
    ASSERT_TRUE(waitState(
        {WorkflowState::kHolding, WorkflowState::kFailed, WorkflowState::kStopped}, kMotionMs))
        << session::toString(state());
    if (state() == WorkflowState::kHolding) {
      picked = o;
      break;
    }
    std::printf("pick of %s ended %s: %s\n", o->name.c_str(), session::toString(state()),
                c().workflow().reason().c_str());
    EXPECT_FALSE(app_->window().controlPanel().reasonText().isEmpty());
    ASSERT_LT(picks, kMaxPicks) << "no pick held in " << kMaxPicks << " tries";
    click(app_->window().actions().back);  // dismiss
    ASSERT_TRUE(waitState({WorkflowState::kLive}, 5'000)) << session::toString(state());
  }
  ASSERT_NE(picked, nullptr) << "no object was picked";
  auto held = freshTruth(truth->sequence);
  ASSERT_TRUE(held);
  ASSERT_TRUE(held->held_object.has_value()) << "the simulator says nothing is in the hand";
  EXPECT_EQ(*held->held_object, picked->name);

  // Place: free spots until one is proposed.
  const sim::FreeSpot* spot = nullptr;
  for (const sim::FreeSpot& s : truth->free_spots) {
    tap(cv::Point(s.u, s.v));
    ASSERT_TRUE(waitState({WorkflowState::kPlaceProposalShown, WorkflowState::kPlaceRejected},
                          kAnswerMs))
        << session::toString(state());
    if (state() == WorkflowState::kPlaceProposalShown) {
      spot = &s;
      break;
    }
  }
  ASSERT_NE(spot, nullptr) << "every place target was rejected";
  click(app_->window().actions().confirm);
  ASSERT_EQ(state(), WorkflowState::kPlacing);
  ASSERT_TRUE(waitState({WorkflowState::kDone, WorkflowState::kFailed, WorkflowState::kStopped},
                        kMotionMs))
      << session::toString(state());
  ASSERT_EQ(state(), WorkflowState::kDone) << c().workflow().reason();

  const auto counters = app_->link().counters();
  EXPECT_GE(counters.graspsSent, 1u);
  EXPECT_GE(counters.placesSent, 1u);
  EXPECT_EQ(counters.dropped, 0u) << counters.lastDropReason;
  auto after = freshTruth(held->sequence);
  ASSERT_TRUE(after);
  EXPECT_FALSE(after->held_object.has_value());
  const sim::VisibleObject* o = after->find(picked->name);
  ASSERT_NE(o, nullptr);
  const double off = std::hypot(o->position_base[0] - spot->point_base[0],
                                o->position_base[1] - spot->point_base[1]);
  EXPECT_LT(off, kPlaceToleranceM) << picked->name << " lies at (" << o->position_base[0] << ", "
                                   << o->position_base[1] << ", " << o->position_base[2] << ")";
  // Standing on the table: upright, its centre above the table top by at most half the tallest
  // object's height (the bottle's centre is 0.115 m up) plus a margin.
  EXPECT_TRUE(o->upright) << picked->name;
  EXPECT_GT(o->position_base[2], spot->point_base[2]) << picked->name;
  EXPECT_LT(o->position_base[2] - spot->point_base[2], 0.15) << picked->name;
  for (const auto& t : c().tapLatencies())
    std::printf("tap -> highlight %.1f ms%s\n", t.milliseconds, t.segmented ? " (segmented)" : "");
  std::printf("longest GUI stall %.1f ms\n", app_->stalls().maxStallMs());
}

// A crashed child is reported in the status strip with a Restart button, and the button brings
// it back: the executor is killed (SIGKILL), the strip names it, a tap on Restart starts a new
// one and the link sees a live executor again.
TEST_F(OperatorEndToEnd, CrashedExecutorIsReportedAndRestarted) {
  ASSERT_TRUE(QTest::qWaitFor([&] { return app_->link().executorAlive(); }, kReadyMs));
  SupervisedChild* executor = app_->child("pats-executor");
  ASSERT_NE(executor, nullptr);
  const qint64 firstPid = executor->pid();
  ::kill(static_cast<pid_t>(firstPid), SIGKILL);
  ASSERT_TRUE(QTest::qWaitFor([&] { return !c().linkHealth().children.empty(); }, 10'000));
  EXPECT_EQ(c().linkHealth().children.front().name, "pats-executor");
  EXPECT_EQ(c().linkHealth().children.front().message, "crashed (signal 9)");
  auto* restart = app_->window().statusStrip().findChild<QToolButton*>("restartButton");
  ASSERT_NE(restart, nullptr);
  ASSERT_TRUE(QTest::qWaitFor([&] { return restart->isVisible(); }, 2'000));
  // The liveliness lease runs out: the strip says the link is lost.
  ASSERT_TRUE(QTest::qWaitFor([&] { return !app_->link().executorAlive(); }, 15'000));
  EXPECT_TRUE(QTest::qWaitFor(
      [&] { return app_->window().statusStrip().executorText().contains("reconnecting"); }, 2'000));
  QTest::mouseClick(restart, Qt::LeftButton);
  EXPECT_TRUE(executor->running());
  EXPECT_NE(executor->pid(), firstPid);
  EXPECT_EQ(executor->unexpectedExits(), 1);
  EXPECT_EQ(executor->niceIncrement(), AppOptions{}.childNice);  // restarted just as nice
  ASSERT_TRUE(QTest::qWaitFor([&] { return app_->link().executorAlive(); }, kReadyMs));
  EXPECT_TRUE(QTest::qWaitFor([&] { return c().linkHealth().children.empty(); }, 2'000));
  EXPECT_FALSE(restart->isVisible());
}

// The private domain is chosen by process id; when another embedded robot already publishes
// there (a second station or test run on this host), the app takes another one.
TEST(OperatorDomain, SkipsADomainAnotherRobotUses) {
  comms::useLoopbackConfigUnlessUserSet();
  const int first = 100 + static_cast<int>(getpid() % 100);
  SupervisedChild other("other pats-sim", QString(PATS_BIN_DIR) + "/pats-sim",
                        {"--scene", "tabletop", "--domain", QString::number(first), "--loopback"});
  ASSERT_TRUE(other.start());
  {
    // Wait until it publishes camera frames on that domain.
    const comms::Participant participant(first);
    const comms::TopicCatalog topics;
    const comms::OperatorFeeds feeds(participant, topics);
    ASSERT_TRUE(QTest::qWaitFor([&] { return feeds.latestColor().has_value(); }, 60'000));
  }
  AppOptions o;
  o.binDir = PATS_BIN_DIR;
  OperatorApp app(o);
  EXPECT_NE(app.domainId(), first);
  EXPECT_GE(app.domainId(), 100);
  EXPECT_LT(app.domainId(), 200);
  app.stopChildren();
  other.stop();
  EXPECT_FALSE(other.running());
}

}  // namespace
}  // namespace pats::operator_app
