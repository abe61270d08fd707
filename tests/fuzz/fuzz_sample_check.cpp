// libFuzzer target: the wire-sample validation (runtime/sample_check.hpp) and the Inbox that
// hands accepted samples to the loop, through their public API. Every wire field is arbitrary
// bytes; the receiver's own values (start, tolerance, now) stay in the ranges its command line
// allows. Properties: an accepted sample is complete, finite and not from the future; the
// Inbox's counters add up; the loop only ever sees accepted values.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string_view>

#include <fuzzer/FuzzedDataProvider.h>

#include "teleop/runtime/inbox.hpp"
#include "teleop/runtime/sample_check.hpp"

namespace {

constexpr int kValues = 3;  // values per sample checked here (theta_ext_hat = [B, K, C])

void require(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  teleop::runtime::SampleLimits limits;
  limits.start_realtime_ns = in.ConsumeIntegralInRange<std::int64_t>(1, std::int64_t{1} << 62);  // --start-at-ns
  limits.future_tolerance_ns = in.ConsumeIntegralInRange<std::int64_t>(0, 10'000'000'000);       // <= 10 s
  limits.allow_before_start = in.ConsumeBool();
  const std::uint32_t expected = in.ConsumeIntegralInRange<std::uint32_t>(1, kValues);
  teleop::runtime::Inbox inbox(4, expected);
  std::uint64_t offered = 0;
  while (in.remaining_bytes() > 0 && offered < 64) {
    const std::uint32_t count = in.ConsumeIntegral<std::uint32_t>();  // n_joints on the wire
    double values[kValues];
    for (double& v : values) v = in.ConsumeFloatingPoint<double>();
    const std::int64_t stamp_ns = in.ConsumeIntegral<std::int64_t>();
    const double t_exp = in.ConsumeFloatingPoint<double>();
    const std::int64_t now_ns = in.ConsumeIntegralInRange<std::int64_t>(0, std::int64_t{1} << 62);
    const auto fault = teleop::runtime::check_sample(count, expected, values, stamp_ns, t_exp, now_ns, limits);
    ++offered;
    if (fault != teleop::runtime::SampleFault::kNone) {
      require(std::string_view(teleop::runtime::to_string(fault)) != "ok");
      inbox.reject(fault);
      continue;
    }
    require(count == expected && std::isfinite(t_exp));
    for (std::uint32_t i = 0; i < expected; ++i) require(std::isfinite(values[i]));
    require(stamp_ns <= now_ns + limits.future_tolerance_ns);
    teleop::runtime::Arrival a;
    a.t_exp = t_exp;
    a.t_arrival = 1e-9 * static_cast<double>(now_ns - limits.start_realtime_ns);
    a.width = expected;
    a.values = values;
    inbox.accept(a);
    if (in.ConsumeBool())
      inbox.drain_until(std::numeric_limits<double>::infinity(), [&](const auto& item) {
        require(item.width == expected);
        for (std::uint32_t i = 0; i < item.width; ++i) require(std::isfinite(item.values[i]));
      });
  }
  require(inbox.received() + inbox.overflow() + inbox.invalid_total() == offered);
  return 0;
}
