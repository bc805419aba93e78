// The attack library on hand-made sample streams: every kind, the seeded
// random windows, the Bernoulli drops, and the composition order.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <utility>

#include "attacker/attack.hpp"
#include "attacker/attack_kinds.hpp"
#include "resbed/registry.hpp"
#include "resbed/errors.hpp"
#include "resbed/rng.hpp"

namespace resbed {
namespace {

constexpr double h = 1e-3;
const LinkId kMeas1{LinkKind::kMeasurement, 0, 1, -1};
const LinkId kMeas2{LinkKind::kMeasurement, 0, 2, -1};
const LinkId kEst12{LinkKind::kEstimate, 1, 2, -1};
const LinkId kAct1{LinkKind::kActuation, 1, 0, 0};

LinkSample sample(LinkId link, int channel, uint32_t k, std::vector<double> v, bool ack = false) {
  return LinkSample{link, channel, ack, k, k * h, std::move(v), k};
}

AttackTarget target(std::vector<LinkId> links, std::vector<int> channels = {}) {
  return AttackTarget{{links.begin(), links.end()}, {channels.begin(), channels.end()}};
}

AttackSpec spec(std::string name, std::string kind, std::vector<LinkId> links) {
  AttackSpec s;
  s.name = std::move(name);
  s.kind = std::move(kind);
  s.links = std::move(links);
  return s;
}

const AttackContext kCtx{h, 10.0, 42};

// ---------------------------------------------------------------------- DoS

TEST(DosAttack, DropsBothDirectionsInWindowOnly) {
  DosAttack dos("d", target({kEst12}), DosSchedule({{0.1, 0.2}}), h, 10.0);
  for (uint32_t k : {99u, 200u}) {
    auto s = sample(kEst12, -1, k, {1.0});
    EXPECT_EQ(dos.apply(s), Action::kNone) << k;
  }
  for (uint32_t k : {100u, 150u, 199u}) {
    auto data = sample(kEst12, -1, k, {1.0});
    auto ack = sample(kEst12, -1, k, {}, true);
    EXPECT_EQ(dos.apply(data), Action::kDrop) << k;
    EXPECT_EQ(dos.apply(ack), Action::kDrop) << k;
  }
  auto other = sample(kMeas1, 0, 150, {1.0});
  EXPECT_EQ(dos.apply(other), Action::kNone);
}

TEST(DosAttack, ChannelSubsetOnMeasurementLink) {
  DosAttack dos("d", target({kMeas1}, {1}), DosSchedule({{0.0, 1.0}}), h, 10.0);
  auto c0 = sample(kMeas1, 0, 5, {1.0});
  auto c1 = sample(kMeas1, 1, 5, {1.0});
  EXPECT_EQ(dos.apply(c0), Action::kNone);
  EXPECT_EQ(dos.apply(c1), Action::kDrop);
}

TEST(RandomWindows, ReproducibleFromSeedAndWithinBounds) {
  ActivationSpec a;
  a.mode = ActivationSpec::Mode::kRandom;
  a.min_duration = 0.1, a.max_duration = 0.5, a.min_gap = 0.2, a.max_gap = 1.0, a.start = 1.0, a.end = 50.0;
  const auto w1 = random_windows(a, 100.0, 7);
  const auto w2 = random_windows(a, 100.0, 7);
  const auto w3 = random_windows(a, 100.0, 8);
  EXPECT_EQ(w1, w2);
  EXPECT_NE(w1, w3);
  ASSERT_GT(w1.size(), 20u);
  double prev_end = a.start;
  for (std::size_t i = 0; i < w1.size(); ++i) {
    const auto [s, e] = w1[i];
    EXPECT_GE(s - prev_end, a.min_gap - 1e-12);
    EXPECT_LE(s - prev_end, a.max_gap + 1e-12);
    EXPECT_LE(e, a.end);
    if (i + 1 < w1.size()) {
      EXPECT_GE(e - s, a.min_duration - 1e-12);
      EXPECT_LE(e - s, a.max_duration + 1e-12);
    }
    prev_end = e;
  }
  // The first window is exactly what the generator's first draws say.
  Rng rng(7);
  const double s0 = 1.0 + rng.uniform(0.2, 1.0);
  const double d0 = rng.uniform(0.1, 0.5);
  EXPECT_EQ(w1[0], std::make_pair(s0, s0 + d0));
}

TEST(RandomWindows, DosDrawsFromItsOwnNamedStream) {
  AttackSpec s = spec("rnd", "dos", {kEst12});
  s.spec = AnySpec(DosAttackSpec{});
  s.activation.mode = ActivationSpec::Mode::kRandom;
  s.activation.min_duration = 0.05, s.activation.max_duration = 0.1;
  s.activation.min_gap = 0.2, s.activation.max_gap = 0.4;
  const auto w = activation_windows(s, kCtx);
  EXPECT_EQ(w, random_windows(s.activation, kCtx.duration + h, derive_seed(42, "attack.rnd")));
  AttackSpec other = s;
  other.name = "rnd2";
  EXPECT_NE(w, activation_windows(other, kCtx));
  // The drop pattern follows the windows step by step.
  auto attack = make_attack(s, kCtx);
  const DosSchedule sched(w);
  int dropped = 0;
  for (uint32_t k = 0; k <= 10000; ++k) {
    auto x = sample(kEst12, -1, k, {0.0});
    const bool drop = attack->apply(x) == Action::kDrop;
    EXPECT_EQ(drop, sched.active_at_step(k, h)) << k;
    dropped += drop;
  }
  EXPECT_GT(dropped, 0);
}

TEST(PeriodicWindows, Jamming) {
  ActivationSpec a;
  a.period = 0.5, a.on = 0.1, a.phase = 0.25, a.start = 1.0, a.end = 3.0;
  const auto w = periodic_windows(a, 100.0);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w[0], std::make_pair(1.25, 1.35));
  EXPECT_EQ(w[3], std::make_pair(2.75, 2.85));
  a.end = 2.8;
  EXPECT_EQ(periodic_windows(a, 100.0).back(), std::make_pair(2.75, 2.8));
}

TEST(DosAttack, BernoulliIsSeededPerSampleAndHasTheRightRate) {
  DosAttack a("b", target({kEst12}), DosSchedule({{0.0, 100.0}}), h, 100.0, 0.3, 99);
  DosAttack b("b", target({kEst12}), DosSchedule({{0.0, 100.0}}), h, 100.0, 0.3, 99);
  DosAttack c("b", target({kEst12}), DosSchedule({{0.0, 100.0}}), h, 100.0, 0.3, 100);
  int dropped = 0, differ = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    auto x = sample(kEst12, -1, k, {0.0}), y = x, z = x;
    const bool dx = a.apply(x) == Action::kDrop;
    EXPECT_EQ(dx, b.apply(y) == Action::kDrop);
    differ += dx != (c.apply(z) == Action::kDrop);
    dropped += dx;
  }
  // Independent of the order of the samples: apply again, backwards.
  for (int k = n - 1; k >= n - 100; --k) {
    auto x = sample(kEst12, -1, k, {0.0});
    auto y = x;
    EXPECT_EQ(a.apply(x), b.apply(y));
  }
  EXPECT_NEAR(dropped / double(n), 0.3, 0.015);
  EXPECT_GT(differ, n / 10);
}

// ---------------------------------------------------------------------- FDI

TEST(FdiAttack, ConstantBiasInWindows) {
  FdiAttack a("f", "fdi", target({kMeas1}, {0}), DosSchedule({{0.01, 0.02}}), h, 10.0, FdiAttack::Mode::kBias, 0.5,
              std::nullopt);
  auto before = sample(kMeas1, 0, 9, {1.0, 2.0});
  EXPECT_EQ(a.apply(before), Action::kNone);
  EXPECT_EQ(before.values, (std::vector<double>{1.0, 2.0}));
  auto in = sample(kMeas1, 0, 10, {1.0, 2.0});
  EXPECT_EQ(a.apply(in), Action::kAlter);
  EXPECT_EQ(in.values, (std::vector<double>{1.5, 2.5}));
  auto other_channel = sample(kMeas1, 1, 10, {1.0});
  EXPECT_EQ(a.apply(other_channel), Action::kNone);
  auto after = sample(kMeas1, 0, 20, {1.0});
  EXPECT_EQ(a.apply(after), Action::kNone);
}

TEST(FdiAttack, ExpressionOfTimeInSeconds) {
  FdiAttack a("f", "fdi", target({kEst12}), DosSchedule({{1.0, 11.0}}), h, 10.0, FdiAttack::Mode::kSignal, 0.0,
              TimeExpression("2 + sin(pi*t + 0.2)"));
  for (uint32_t k : {1000u, 1234u, 5000u, 9999u}) {
    auto s = sample(kEst12, -1, k, {1.0, -1.0});
    ASSERT_EQ(a.apply(s), Action::kAlter);
    const double f = 2.0 + std::sin(std::numbers::pi * (k * h) + 0.2);
    EXPECT_NEAR(s.values[0], 1.0 + f, 1e-14) << k;
    EXPECT_NEAR(s.values[1], -1.0 + f, 1e-14) << k;
  }
  auto ack = sample(kEst12, -1, 2000, {}, true);
  EXPECT_EQ(a.apply(ack), Action::kNone);  // acks carry no data
}

TEST(TimeExpression, RejectsBadSyntaxAndUnknownNames) {
  EXPECT_THROW(TimeExpression("2 + sin(pi*t"), Error);
  EXPECT_THROW(TimeExpression("2 * x"), Error);
  EXPECT_DOUBLE_EQ(TimeExpression("t^2")(3.0), 9.0);
}

// The kept (t, f(t)) must never answer for another t: not for a neighbour,
// not for -0.0 after +0.0 (1/t tells them apart), and a moved expression
// still evaluates its own text.
TEST(TimeExpression, KeptValueAnswersOnlyForTheSameBits) {
  TimeExpression f("2 + sin(pi*t + 0.2)");
  const double t1 = 20.0015, t2 = std::nextafter(t1, 30.0);
  const double f1 = TimeExpression("2 + sin(pi*t + 0.2)")(t1);  // fresh: nothing kept yet
  const double f2 = TimeExpression("2 + sin(pi*t + 0.2)")(t2);
  ASSERT_NE(f1, f2);
  EXPECT_EQ(f(t1), f1);
  EXPECT_EQ(f(t1), f1);
  EXPECT_EQ(f(t2), f2);
  EXPECT_EQ(f(t1), f1);

  TimeExpression inverse("1/t");
  EXPECT_EQ(inverse(0.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(inverse(-0.0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(inverse(4.0), 0.25);

  TimeExpression moved(std::move(f));
  EXPECT_EQ(moved(t2), f2);
  EXPECT_EQ(moved(t1), f1);
}

TEST(FdiAttack, ScaleAndReplace) {
  FdiAttack scale("s", "fdi", target({kMeas2}), DosSchedule({{0.0, 1.0}}), h, 10.0, FdiAttack::Mode::kScale, -0.5,
                  std::nullopt);
  FdiAttack replace("r", "fdi", target({kMeas2}), DosSchedule({{0.0, 1.0}}), h, 10.0, FdiAttack::Mode::kValue, 7.0,
                    std::nullopt);
  auto s = sample(kMeas2, 0, 3, {2.0, -4.0});
  EXPECT_EQ(scale.apply(s), Action::kAlter);
  EXPECT_EQ(s.values, (std::vector<double>{-1.0, 2.0}));
  EXPECT_EQ(replace.apply(s), Action::kAlter);
  EXPECT_EQ(s.values, (std::vector<double>{7.0, 7.0}));
}

TEST(SparseAttack, UnboundedRampOnFixedChannels) {
  AttackSpec s = spec("ramp", "sparse", {kMeas1});
  s.channels = {1};
  s.spec = AnySpec(SparseAttackSpec{"10*t"});
  s.activation.mode = ActivationSpec::Mode::kFrom;
  s.activation.from = 1.0;
  auto a = make_attack(s, kCtx);
  EXPECT_EQ(a->kind(), "sparse");
  auto c0 = sample(kMeas1, 0, 5000, {0.0});
  EXPECT_EQ(a->apply(c0), Action::kNone);
  double prev = -1;
  for (uint32_t k = 1000; k <= 10000; k += 1000) {
    auto c1 = sample(kMeas1, 1, k, {0.0});
    ASSERT_EQ(a->apply(c1), Action::kAlter);
    EXPECT_NEAR(c1.values[0], 10.0 * k * h, 1e-12);
    EXPECT_GT(c1.values[0], prev);  // grows without bound
    prev = c1.values[0];
  }
  EXPECT_EQ(a->active_windows(), (std::vector<std::pair<double, double>>{{1.0, 10.0}}));
}

// ------------------------------------------------------------------- replay

TEST(ReplayAttack, ReproducesTheRecordedWindow) {
  ReplayAttack r("r", target({kMeas1}), {0.010, 0.015}, 0.100, h, 10.0);
  EXPECT_EQ(r.record_begin(), 10u);
  EXPECT_EQ(r.record_end(), 15u);
  EXPECT_EQ(r.play_begin(), 100u);
  EXPECT_EQ(r.play_end(), 105u);
  auto live = [](uint32_t k, int ch) { return std::vector<double>{double(k), double(100 * ch + k)}; };
  for (uint32_t k = 0; k < 120; ++k) {
    for (int ch : {0, 1}) {
      auto s = sample(kMeas1, ch, k, live(k, ch));
      const Action a = r.apply(s);
      if (k >= 100 && k < 105) {
        ASSERT_EQ(a, Action::kReplay) << k;
        EXPECT_EQ(s.values, live(k - 90, ch)) << k;  // step 100 plays step 10, ...
      } else {
        EXPECT_EQ(a, Action::kNone) << k;
        EXPECT_EQ(s.values, live(k, ch)) << k;
      }
    }
  }
  EXPECT_EQ(r.active_windows(), (std::vector<std::pair<double, double>>{{0.1, 0.105}}));
}

TEST(ReplayAttack, NothingRecordedLetsLiveSamplePass) {
  ReplayAttack r("r", target({kEst12}), {0.0, 0.002}, 0.01, h, 10.0);
  auto s0 = sample(kEst12, -1, 0, {5.0});
  r.apply(s0);  // step 1 is never seen (dropped upstream)
  auto p0 = sample(kEst12, -1, 10, {1.0});
  auto p1 = sample(kEst12, -1, 11, {1.0});
  EXPECT_EQ(r.apply(p0), Action::kReplay);
  EXPECT_EQ(p0.values, std::vector<double>{5.0});
  EXPECT_EQ(r.apply(p1), Action::kNone);
  EXPECT_EQ(p1.values, std::vector<double>{1.0});
}

// ----------------------------------------------------------- actuator fault

TEST(ActuatorFault, ScalesFromTWithEitherSign) {
  for (double delta : {0.4, -1.0}) {
    ActuatorFaultAttack f("a", target({kAct1}), 0.5, delta, h, 10.0);
    auto before = sample(kAct1, 0, 499, {2.0});
    EXPECT_EQ(f.apply(before), Action::kNone);
    EXPECT_EQ(before.values[0], 2.0);
    auto at = sample(kAct1, 0, 500, {2.0});
    EXPECT_EQ(f.apply(at), Action::kAlter);
    EXPECT_EQ(at.values[0], 2.0 * delta);
    EXPECT_EQ(std::signbit(at.values[0]), delta < 0);
    auto late = sample(kAct1, 0, 10000, {-3.0});
    EXPECT_EQ(f.apply(late), Action::kAlter);
    EXPECT_EQ(late.values[0], -3.0 * delta);
  }
  EXPECT_THROW(ActuatorFaultAttack("z", target({kAct1}), 0.5, 0.0, h, 10.0), Error);
}

TEST(ActuatorFault, ScalesOnlyTheListedElementsOfAMultiInputChannel) {
  // (6.3) per actuator: delta_{i,2} = 0.7 on the second torque of a 2-input channel.
  ActuatorFaultAttack f("a", target({kAct1}), 0.5, 0.7, h, 10.0, {1});
  auto at = sample(kAct1, 0, 600, {2.0, -4.0});
  EXPECT_EQ(f.apply(at), Action::kAlter);
  EXPECT_EQ(at.values[0], 2.0);
  EXPECT_EQ(at.values[1], -4.0 * 0.7);
  auto before = sample(kAct1, 0, 400, {2.0, -4.0});
  EXPECT_EQ(f.apply(before), Action::kNone);
  EXPECT_EQ(before.values, (std::vector<double>{2.0, -4.0}));
}

// -------------------------------------------------------------------- delay

TEST(DelayAttack, MovesDeliveryStepInWindow) {
  DelayAttack d("d", target({kEst12}), DosSchedule({{0.01, 0.02}}), 5, h, 10.0);
  auto before = sample(kEst12, -1, 9, {1.0});
  before.delivery_step = 10;
  EXPECT_EQ(d.apply(before), Action::kNone);
  EXPECT_EQ(before.delivery_step, 10u);
  auto in = sample(kEst12, -1, 10, {1.0});
  in.delivery_step = 11;
  EXPECT_EQ(d.apply(in), Action::kDelay);
  EXPECT_EQ(in.delivery_step, 16u);
  EXPECT_EQ(in.values, std::vector<double>{1.0});
  auto ack = sample(kEst12, -1, 10, {}, true);
  EXPECT_EQ(d.apply(ack), Action::kDelay);
}

// -------------------------------------------------------------- composition

TEST(AttackPipeline, DeclarationOrderComposes) {
  auto make = [](bool bias_first) {
    std::vector<std::unique_ptr<Attack>> v;
    auto bias = std::make_unique<FdiAttack>("bias", "fdi", target({kMeas1}), DosSchedule({{0.0, 1.0}}), h, 10.0,
                                            FdiAttack::Mode::kBias, 1.0, std::nullopt);
    auto scale = std::make_unique<FdiAttack>("scale", "fdi", target({kMeas1}), DosSchedule({{0.0, 1.0}}), h, 10.0,
                                             FdiAttack::Mode::kScale, 2.0, std::nullopt);
    if (bias_first) {
      v.push_back(std::move(bias));
      v.push_back(std::move(scale));
    } else {
      v.push_back(std::move(scale));
      v.push_back(std::move(bias));
    }
    v.push_back(std::make_unique<DelayAttack>("delay", target({kMeas1}), DosSchedule({{0.0, 1.0}}), 3, h, 10.0));
    return AttackPipeline(std::move(v));
  };
  AttackPipeline a = make(true), b = make(false);
  auto sa = sample(kMeas1, 0, 1, {3.0}), sb = sa;
  const PipelineOutcome oa = a.process(sa), ob = b.process(sb);
  EXPECT_EQ(sa.values[0], (3.0 + 1.0) * 2.0);
  EXPECT_EQ(sb.values[0], 3.0 * 2.0 + 1.0);
  EXPECT_TRUE(oa.altered && oa.delayed && !oa.dropped);
  EXPECT_EQ(sa.delivery_step, 4u);
  ASSERT_EQ(oa.acted.size(), 3u);
  EXPECT_EQ(oa.acted[0], std::make_pair(std::size_t{0}, Action::kAlter));
  EXPECT_EQ(oa.acted[2], std::make_pair(std::size_t{2}, Action::kDelay));
}

TEST(AttackPipeline, DropEndsThePipeline) {
  std::vector<std::unique_ptr<Attack>> v;
  v.push_back(std::make_unique<FdiAttack>("bias", "fdi", target({kEst12}), DosSchedule({{0.0, 1.0}}), h, 10.0,
                                          FdiAttack::Mode::kBias, 1.0, std::nullopt));
  v.push_back(std::make_unique<DosAttack>("dos", target({kEst12}), DosSchedule({{0.0, 0.5}}), h, 10.0));
  auto replay = std::make_unique<ReplayAttack>("rep", target({kEst12}), std::make_pair(0.0, 0.1), 0.6, h, 10.0);
  ReplayAttack* rp = replay.get();
  v.push_back(std::move(replay));
  AttackPipeline p(std::move(v));
  auto s = sample(kEst12, -1, 10, {0.0});
  const PipelineOutcome o = p.process(s);
  EXPECT_TRUE(o.dropped);
  ASSERT_EQ(o.acted.size(), 2u);  // bias, then the drop; replay never saw it
  EXPECT_EQ(o.acted[1].second, Action::kDrop);
  auto play = sample(kEst12, -1, 610, {9.0});
  EXPECT_EQ(rp->apply(play), Action::kNone);  // step 10 was not recorded
}

TEST(ActivationWindows, AlwaysAndFromCoverTheLastSample) {
  AttackSpec s = spec("x", "fdi", {kEst12});
  EXPECT_EQ(activation_windows(s, kCtx), (std::vector<std::pair<double, double>>{{0.0, 10.0 + h}}));
  s.activation.mode = ActivationSpec::Mode::kFrom;
  s.activation.from = 2.5;
  const DosSchedule w(activation_windows(s, kCtx));
  EXPECT_FALSE(w.active_at_step(2499, h));
  EXPECT_TRUE(w.active_at_step(2500, h));
  EXPECT_TRUE(w.active_at_step(10000, h));
  EXPECT_EQ(clip_windows(w.windows(), 10.0), (std::vector<std::pair<double, double>>{{2.5, 10.0}}));
}

// ------------------------------------------------------------ the gallery

TEST(AttackGallery, LoadsEveryKindAndRoundTrips) {
  const std::string path = std::string(RESBED_SOURCE_DIR) + "/scenarios/attack_gallery.yaml";
  const Scenario a = load_scenario(path);
  std::set<std::string> kinds;
  for (const auto& at : a.attacks) kinds.insert(at.kind);
  EXPECT_EQ(kinds, (std::set<std::string>{"dos", "fdi", "sparse", "replay", "actuator_fault", "delay"}));
  const auto by_name = [&](const Scenario& sc, const std::string& n) -> const AttackSpec& {
    for (const auto& at : sc.attacks)
      if (at.name == n) return at;
    throw Error("no attack " + n);
  };
  EXPECT_EQ(by_name(a, "dos_random").activation.mode, ActivationSpec::Mode::kRandom);
  EXPECT_EQ(by_name(a, "dos_bernoulli").as<DosAttackSpec>().probability, 0.3);
  EXPECT_EQ(by_name(a, "dos_jamming").activation.period, 0.5);
  EXPECT_EQ(by_name(a, "fdi_bias").channels, std::vector<int>{0});
  EXPECT_EQ(by_name(a, "fdi_signal").as<FdiAttackSpec>().mode, FdiMode::kSignal);
  EXPECT_EQ(by_name(a, "fdi_signal").as<FdiAttackSpec>().signal, "2 + sin(pi*t + 0.2)");
  EXPECT_EQ(by_name(a, "sparse_ramp").channels, std::vector<int>{1});
  EXPECT_EQ(by_name(a, "replay_sensor_4").as<ReplayAttackSpec>().record, std::make_pair(0.2, 0.7));
  EXPECT_EQ(by_name(a, "actuator_reversal").as<ActuatorFaultAttackSpec>().delta, -1.0);
  EXPECT_EQ(by_name(a, "actuator_reversal").links, (std::vector<LinkId>{{LinkKind::kActuation, 1, 0, 0}}));
  EXPECT_EQ(by_name(a, "delay_50").as<DelayAttackSpec>().steps, 50);

  const std::string tmp = (std::filesystem::temp_directory_path() / "resbed_gallery_resolved.yaml").string();
  std::ofstream(tmp) << scenario_to_yaml(a);
  const Scenario b = load_scenario(tmp);
  EXPECT_EQ(scenario_to_yaml(a), scenario_to_yaml(b));
  ASSERT_EQ(a.attacks.size(), b.attacks.size());
  for (std::size_t i = 0; i < a.attacks.size(); ++i) {
    const AttackSpec &x = a.attacks[i], &y = b.attacks[i];
    SCOPED_TRACE(x.name);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.links, y.links);
    EXPECT_EQ(x.channels, y.channels);
    EXPECT_EQ(x.activation.mode, y.activation.mode);
    EXPECT_EQ(x.activation.intervals, y.activation.intervals);
    EXPECT_EQ(x.activation.from, y.activation.from);
    // Every field of the kind's own spec, through its field list.
    EXPECT_EQ(scenario_differences(a, b), std::vector<std::string>{});
    // The same windows, hence the same random draws, after the round trip.
    const AttackContext ctx{a.step, a.duration, a.seed};
    EXPECT_EQ(activation_windows(x, ctx), activation_windows(y, ctx));
  }
}

}  // namespace
}  // namespace resbed
