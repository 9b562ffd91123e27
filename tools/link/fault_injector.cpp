#include "tools/link/fault_injector.hpp"

#include <random>
#include <utility>

#include "core/link/link_bytes.hpp"
#include "core/link/link_frame.hpp"
#include "core/link/safety_crc.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::link {
namespace {

namespace o = core::link::command_offset;
constexpr std::uint32_t kFrameBits = core::link::kCommandFrameBytes * 8;

// Spreads (seed, index) over the generator's seed space, so neighbouring
// frames and neighbouring seeds get unrelated streams.
std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Every number one frame may need, drawn in a fixed order whatever fires.
struct FrameDraws {
  double drop, corrupt, masquerade, misaddress, duplicate, reorder, delay;
  int flip_count;
  std::uint32_t flip_bits[3];
  std::uint32_t source_xor, destination_xor;  // never 0: the ID always changes
};

FrameDraws Draw(std::uint64_t seed, std::uint64_t index) {
  std::mt19937_64 rng(SplitMix64(seed ^ SplitMix64(index)));
  FrameDraws d{};
  d.drop = Uniform(rng);
  d.corrupt = Uniform(rng);
  d.masquerade = Uniform(rng);
  d.misaddress = Uniform(rng);
  d.duplicate = Uniform(rng);
  d.reorder = Uniform(rng);
  d.delay = Uniform(rng);
  d.flip_count = 1 + static_cast<int>(rng() % 3);
  // Distinct bits: two flips of one bit would cancel.
  for (int i = 0; i < 3; ++i) {
    auto bit = static_cast<std::uint32_t>(rng() % kFrameBits);
    for (int tries = 0; tries < 3; ++tries) {
      bool taken = false;
      for (int j = 0; j < i; ++j) taken = taken || d.flip_bits[j] == bit;
      if (!taken) break;
      bit = (bit + 1) % kFrameBits;
    }
    d.flip_bits[i] = bit;
  }
  d.source_xor = static_cast<std::uint32_t>(rng()) | 1u;
  d.destination_xor = static_cast<std::uint32_t>(rng()) | 1u;
  return d;
}

void RecomputeCrc(std::uint8_t* frame) {
  core::link::le::WriteU32(frame + o::kCrc, core::link::SafetyCrc(frame, o::kCrc));
}

bool ValidCommand(const std::uint8_t* bytes, std::size_t size) {
  core::link::CommandFrame decoded{};
  return core::link::DecodeCommandFrame(bytes, size, decoded) == core::link::FrameVerdict::kOk;
}

void CheckRate(double rate, const char* option) {
  if (!(rate >= 0.0 && rate <= 1.0)) {
    throw ToolError("command line", option, "expected a rate in [0, 1], found " + std::to_string(rate));
  }
}

}  // namespace

void FlipBits(std::uint8_t* frame, const std::uint32_t* bit_positions, int count) {
  for (int i = 0; i < count; ++i) {
    const std::uint32_t bit = bit_positions[i] % kFrameBits;
    frame[bit / 8] = static_cast<std::uint8_t>(frame[bit / 8] ^ (1u << (bit % 8)));
  }
}

void RewriteSourceId(std::uint8_t* frame, std::uint32_t source_id) {
  core::link::le::WriteU32(frame + o::kSourceId, source_id);
  RecomputeCrc(frame);
}

void RewriteDestinationId(std::uint8_t* frame, std::uint32_t destination_id) {
  core::link::le::WriteU32(frame + o::kDestinationId, destination_id);
  RecomputeCrc(frame);
}

void ValidateRates(const FaultRates& r) {
  CheckRate(r.drop, "--drop");
  CheckRate(r.corrupt, "--corrupt");
  CheckRate(r.masquerade, "--masquerade");
  CheckRate(r.misaddress, "--misaddress");
  CheckRate(r.duplicate, "--duplicate");
  CheckRate(r.reorder, "--reorder");
  CheckRate(r.delay, "--delay");
}

std::vector<Outgoing> FaultInjector::OnCommand(const std::uint8_t* bytes, std::size_t size) {
  const std::uint64_t index = counts_.frames_in++;
  std::vector<std::uint8_t> frame(bytes, bytes + size);
  if (!ValidCommand(bytes, size)) {
    ++counts_.passed_invalid;
    return Release({Outgoing{std::move(frame), 0}});
  }
  const FaultRates& r = config_.rates;
  const FrameDraws d = Draw(config_.seed, index);
  if (d.drop < r.drop) {
    ++counts_.dropped;
    return {};
  }
  bool changed = true;
  if (d.corrupt < r.corrupt) {
    FlipBits(frame.data(), d.flip_bits, d.flip_count);
    ++counts_.corrupted;
  } else if (d.masquerade < r.masquerade) {
    RewriteSourceId(frame.data(), core::link::le::ReadU32(frame.data() + o::kSourceId) ^ d.source_xor);
    ++counts_.masqueraded;
  } else if (d.misaddress < r.misaddress) {
    RewriteDestinationId(frame.data(), core::link::le::ReadU32(frame.data() + o::kDestinationId) ^ d.destination_xor);
    ++counts_.misaddressed;
  } else {
    changed = false;
  }
  std::vector<Outgoing> copies{Outgoing{frame, 0}};
  if (!changed && d.duplicate < r.duplicate) {
    copies.push_back(Outgoing{std::move(frame), 0});
    ++counts_.duplicated;
  }
  if (held_.empty() && d.reorder < r.reorder) {
    held_ = std::move(copies);
    ++counts_.reordered;
    return {};
  }
  if (d.delay < r.delay) {
    for (Outgoing& c : copies) c.delay_ms = config_.delay_ms;
    ++counts_.delayed;
  }
  return Release(std::move(copies));
}

// Appends the frame held back by a reorder: it goes after this one.
std::vector<Outgoing> FaultInjector::Release(std::vector<Outgoing> out) {
  for (Outgoing& h : held_) out.push_back(std::move(h));
  held_.clear();
  counts_.frames_out += out.size();
  return out;
}

std::vector<Outgoing> FaultInjector::Flush() { return Release({}); }

}  // namespace tools::link
