// The memory budget's rule (rockd/memory_budget.hpp) and the admission of work by its memory.
#include "rockd/memory_budget.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "rock/normal_transfer.hpp"
#include "rockd/admission.hpp"
#include "rockd/lru_cache.hpp"

namespace rockd {
namespace {

constexpr std::size_t MiB = std::size_t{1} << 20;

MemoryShares shares_of(const MemoryRequest& r) {
  std::string error;
  const auto s = share_memory(r, error);
  EXPECT_TRUE(s) << error;
  return s.value_or(MemoryShares{});
}

TEST(MemoryBudget, SharesAddUpToTheBudget) {
  for (std::size_t budget : {64, 512, 4096}) {
    MemoryRequest r;
    r.budget_mb = budget;
    const MemoryShares s = shares_of(r);
    EXPECT_LE(s.caches() + s.work + s.renderer, budget * MiB);
    EXPECT_GE(s.caches() + s.work + s.renderer, budget * MiB - 16);  // rounding only
    // Bodies 2 : meshes (with their occlusion) 1 : previews 1, and a quarter kept for work.
    EXPECT_EQ(s.work, budget * MiB / 4);
    EXPECT_NEAR(static_cast<double>(s.bodies), 2.0 * static_cast<double>(s.previews), 4.0);
    EXPECT_NEAR(static_cast<double>(s.meshes + s.occlusions), static_cast<double>(s.previews), 4.0);
    EXPECT_EQ(s.occlusions, (s.meshes + s.occlusions) / 8);
  }
}

TEST(MemoryBudget, TheRendererComesOutOfTheBudgetFirst) {
  MemoryRequest r;
  r.renderer_bytes = 112 * MiB;
  const MemoryShares s = shares_of(r);
  EXPECT_EQ(s.renderer, 112 * MiB);
  EXPECT_EQ(s.work, (512 - 112) * MiB / 4);
  EXPECT_LE(s.caches() + s.work + s.renderer, 512 * MiB);
}

TEST(MemoryBudget, TheWorkReserveHoldsTheLargestSinglePieceOfWork) {
  MemoryRequest r;
  r.largest_work_bytes = work_estimate(400'000, Work::preview);
  const MemoryShares s = shares_of(r);
  EXPECT_EQ(s.work, r.largest_work_bytes);
  EXPECT_LE(s.caches() + s.work, 512 * MiB);
  // When it cannot, the error names the flags to change.
  r.budget_mb = 128;
  std::string error;
  EXPECT_FALSE(share_memory(r, error));
  EXPECT_NE(error.find("--memory-mb 128"), std::string::npos) << error;
  EXPECT_NE(error.find("--max-triangles"), std::string::npos) << error;
}

TEST(MemoryBudget, ExplicitCacheSizesOverrideTheirShareAndTheRestSplitTheRemainder) {
  MemoryRequest r;
  r.bodies_mb = 100;
  const MemoryShares s = shares_of(r);
  EXPECT_EQ(s.bodies, 100 * MiB);
  const std::size_t rest = 512 * MiB - s.work - 100 * MiB;
  EXPECT_NEAR(static_cast<double>(s.meshes + s.occlusions), rest / 2.0, 4.0);
  EXPECT_NEAR(static_cast<double>(s.previews), rest / 2.0, 4.0);
  // Overrides beyond the caches' part are refused, naming the flags.
  r.previews_mb = 400;
  std::string error;
  EXPECT_FALSE(share_memory(r, error));
  EXPECT_NE(error.find("--cache-mb + --mesh-cache-mb + --preview-cache-mb"), std::string::npos) << error;
}

TEST(MemoryBudget, ABudgetBelowTheRendererIsRefused) {
  MemoryRequest r;
  r.budget_mb = 100;
  r.renderer_bytes = 112 * MiB;
  std::string error;
  EXPECT_FALSE(share_memory(r, error));
  EXPECT_NE(error.find("--no-renderer"), std::string::npos) << error;
}

// The plan rockd starts with (server main): the work reserve holds its largest single piece of
// work, and textures= is cut down to what that reserve can bake beside the largest rock.
TEST(MemoryBudget, ThePlanBakesTheLargestTexturesTheWorkReserveHolds) {
  MemoryPlanRequest r;
  r.memory.renderer_bytes = 115 * MiB;
  r.renderer = true;
  std::string error;
  const auto plan = plan_memory(r, error);
  ASSERT_TRUE(plan) << error;
  EXPECT_GE(plan->shares.work, work_estimate(400'000, Work::preview));
  EXPECT_EQ(plan->max_texture_pixels, 1024);  // 2048's bake would not fit the reserve
  EXPECT_LE(work_estimate(400'000, Work::glb) + texture_work(1024), plan->shares.work);
  EXPECT_GT(work_estimate(400'000, Work::glb) + texture_work(2048), plan->shares.work);
  // Asked for, 2048 is planned for: the reserve grows to hold it (beside a finer rock of up to
  // 1,310,720 triangles to bake its normal map from, which 512 MiB cannot hold).
  r.max_textures = 2048;
  EXPECT_FALSE(plan_memory(r, error));
  r.memory.budget_mb = 768;
  const auto asked = plan_memory(r, error);
  ASSERT_TRUE(asked) << error;
  EXPECT_EQ(asked->max_texture_pixels, 2048);
  EXPECT_GE(asked->shares.work, work_estimate(400'000, Work::glb) + texture_work(2048) +
                                    work_estimate(rock::kMaxBakeSourceTriangles, Work::bake_source));
  // A budget too small for it says which flags to change.
  r.memory.budget_mb = 256;
  EXPECT_FALSE(plan_memory(r, error));
  EXPECT_NE(error.find("--memory-mb 256"), std::string::npos) << error;
  // Without a renderer no preview counts: a quarter of a larger budget bakes 2048 beside small
  // rocks (and the finer rock it reads).
  MemoryPlanRequest small;
  small.max_triangles = 20'000;
  small.memory.budget_mb = 2048;
  const auto meshes_only = plan_memory(small, error);
  ASSERT_TRUE(meshes_only) << error;
  EXPECT_EQ(meshes_only->shares.work, 2048 * MiB / 4);
  EXPECT_EQ(meshes_only->max_texture_pixels, 2048);
}

TEST(MemoryBudget, ResidentMemoryIsReadFromProc) {
  EXPECT_GT(resident_bytes(), MiB);
  EXPECT_GT(anonymous_resident_bytes(), 0u);
  EXPECT_LE(anonymous_resident_bytes(), resident_bytes());
}

TEST(Admission, WorkWaitsUntilItsMemoryFitsBesideTheRest) {
  Admission a(4, 8, 100);  // four slots, 100 bytes of work
  auto first = a.acquire(std::chrono::milliseconds(0), 60);
  ASSERT_TRUE(first);
  // Other threads: 60 + 60 > 100, so that one waits and gives up at its deadline; 60 + 40 fits.
  std::atomic<bool> got{true};
  std::thread t([&] { got = static_cast<bool>(a.acquire(std::chrono::milliseconds(20), 60)); });
  t.join();
  EXPECT_FALSE(got);
  std::thread fits([&] { got = static_cast<bool>(a.acquire(std::chrono::milliseconds(0), 40)); });
  fits.join();
  EXPECT_TRUE(got);
  // Released memory lets the waiter in.
  std::thread waiter([&] { got = static_cast<bool>(a.acquire(std::chrono::seconds(5), 60)); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  first = Admission::Slot{};
  waiter.join();
  EXPECT_TRUE(got);
}

TEST(Admission, WorkLargerThanTheReserveRunsAlone) {
  Admission a(4, 8, 100);
  {
    auto big = a.acquire(std::chrono::milliseconds(0), 500);
    ASSERT_TRUE(big);
    std::atomic<bool> got{true};
    std::thread t([&] { got = static_cast<bool>(a.acquire(std::chrono::milliseconds(20), 1)); });
    t.join();
    EXPECT_FALSE(got);
  }
  EXPECT_EQ(a.inflight(), 0u);
}

// Bodies the caches evicted while slow readers are still being sent them hold memory the caches'
// shares no longer count: the work reserve does, so new work waits until they have gone (nobody
// signals that: the waiter looks again every 50 ms), and gives up at its deadline meanwhile.
TEST(Admission, BodiesStillBeingSentCountAsWorkInProgress) {
  std::atomic<std::size_t> being_sent{70};
  Admission a(4, 8, 100, [&] { return being_sent.load(); });
  EXPECT_FALSE(a.acquire(std::chrono::milliseconds(30), 40)) << "70 + 40 > 100";
  EXPECT_TRUE(a.acquire(std::chrono::milliseconds(0), 30)) << "70 + 30 fits";
  std::atomic<bool> got{false};
  std::thread waiter([&] { got = static_cast<bool>(a.acquire(std::chrono::seconds(5), 40)); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(got);
  being_sent = 0;  // the slow readers finished
  waiter.join();
  EXPECT_TRUE(got);
  // A piece larger than the reserve runs alone only while the reserve is mostly free.
  being_sent = 60;
  EXPECT_FALSE(a.acquire(std::chrono::milliseconds(0), 500));
  being_sent = 40;
  EXPECT_TRUE(a.acquire(std::chrono::milliseconds(0), 500));
}

TEST(MemoryBudget, BodiesAreCountedWhileAliveWhetherCachedOrNot) {
  const std::size_t before = Body::live_bytes();
  {
    auto body = std::make_shared<Body>();
    body->bytes.assign(1 << 20, 'x');
    body->account();
    body->account();  // once only
    EXPECT_EQ(Body::live_bytes() - before, size_in_bytes(*body));
    LruCache<Body> cache(64);  // too small to keep it: evicted at once, still alive here
    cache.put("k", body);
    EXPECT_EQ(cache.stats().bytes, 0u);
    EXPECT_EQ(Body::live_bytes() - before, size_in_bytes(*body));
  }
  EXPECT_EQ(Body::live_bytes(), before);
}

TEST(MemoryBudget, PreviewsCountTheirPixels) {
  EXPECT_EQ(preview_pixels_work(2048, 2048), std::size_t{192} << 20);
  EXPECT_EQ(preview_pixels_work(256, 256), std::size_t{3} << 20);
}

TEST(Admission, ASlotHolderAskingAgainGetsANestedSlotAtOnce) {
  Admission a(1, 0, 100);  // one slot, no queue
  auto outer = a.acquire(std::chrono::milliseconds(0), 80);
  ASSERT_TRUE(outer);
  auto inner = a.acquire(std::chrono::milliseconds(0), 80);  // the encoder's generation
  EXPECT_TRUE(inner);
  EXPECT_EQ(a.inflight(), 1u);
  // Another thread finds the slot taken.
  std::atomic<bool> got{true};
  std::thread t([&] { got = static_cast<bool>(a.acquire(std::chrono::milliseconds(0), 1)); });
  t.join();
  EXPECT_FALSE(got);
}

}  // namespace
}  // namespace rockd
