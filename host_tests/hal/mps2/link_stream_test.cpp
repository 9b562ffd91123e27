// The boards' byte-stream reception of the operator link
// (hal/mps2/link_stream.hpp), with the ring filled as the receive interrupt
// fills it: frames through the deframer, the per-cycle byte budget, frames
// split over cycles, resynchronisation after garbage, long payloads handed on
// cut, and bytes lost to a full ring reported as a transport fault.
#include "hal/mps2/link_stream.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "core/link/link_frame.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;
using hal::mps2::LinkByteRing;
using hal::mps2::LinkStreamReceiver;

Bytes CommandFrame(std::uint32_t sequence) {
  core::link::CommandFrame f{};
  f.sequence = sequence;
  f.source_id = 7;
  f.destination_id = 9;
  f.timestamp_us = 1000u * sequence;
  std::uint8_t bytes[core::link::kCommandFrameBytes];
  core::link::EncodeCommandFrame(f, bytes);
  return Bytes(bytes, bytes + sizeof(bytes));
}

Bytes Stuffed(const Bytes& payload) {
  Bytes out(core::link::CobsEncodedBytes(payload.size()) + 1);
  out.resize(core::link::CobsEncode(payload.data(), payload.size(), out.data(), out.size()));
  return out;
}

void Feed(LinkByteRing& ring, const Bytes& bytes) {
  for (const std::uint8_t b : bytes) ring.Push(b);
}

// Every frame one cycle yields, in order.
std::vector<Bytes> Cycle(LinkStreamReceiver& rx, LinkByteRing& ring) {
  rx.StartCycle();
  std::vector<Bytes> frames;
  std::uint8_t buffer[core::link::kReceiveBufferBytes];
  std::size_t size = 0;
  for (int i = 0; i < 100; ++i) {
    const core::Status got = rx.Receive(ring, buffer, size);
    if (got == core::Status::kUnavailable) break;
    EXPECT_EQ(got, core::Status::kOk);
    frames.emplace_back(buffer, buffer + size);
  }
  return frames;
}

TEST(LinkStream, FramesComeThroughWhole) {
  LinkByteRing ring;
  LinkStreamReceiver rx;
  for (std::uint32_t s = 1; s <= 3; ++s) Feed(ring, Stuffed(CommandFrame(s)));
  const std::vector<Bytes> frames = Cycle(rx, ring);
  ASSERT_EQ(frames.size(), 3u);
  for (std::uint32_t s = 1; s <= 3; ++s) EXPECT_EQ(frames[s - 1], CommandFrame(s));
  EXPECT_EQ(rx.stats().frames, 3u);
  EXPECT_EQ(rx.stats().bytes, 3 * (core::link::kCommandFrameBytes + 2));
}

TEST(LinkStream, ACycleTakesAtMostItsBudgetAndTheRestWaits) {
  LinkByteRing ring;
  LinkStreamReceiver rx;
  const std::size_t wire = core::link::kCommandFrameBytes + 2;
  for (std::uint32_t s = 1; s <= 10; ++s) Feed(ring, Stuffed(CommandFrame(s)));
  const std::vector<Bytes> first = Cycle(rx, ring);
  EXPECT_EQ(first.size(), hal::mps2::kLinkRxBytesPerCycle / wire);
  EXPECT_EQ(rx.stats().bytes, hal::mps2::kLinkRxBytesPerCycle);
  const std::vector<Bytes> second = Cycle(rx, ring);
  ASSERT_EQ(first.size() + second.size(), 10u);
  EXPECT_EQ(second.back(), CommandFrame(10));  // the frame cut by the budget was finished, not lost
  EXPECT_EQ(rx.stats().dropped, 0u);
}

TEST(LinkStream, AFrameSplitOverTwoCyclesArrivesInTheSecond) {
  LinkByteRing ring;
  LinkStreamReceiver rx;
  const Bytes wire = Stuffed(CommandFrame(5));
  Feed(ring, Bytes(wire.begin(), wire.begin() + 17));
  EXPECT_TRUE(Cycle(rx, ring).empty());
  Feed(ring, Bytes(wire.begin() + 17, wire.end()));
  const std::vector<Bytes> frames = Cycle(rx, ring);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], CommandFrame(5));
}

TEST(LinkStream, GarbageCostsOnlyItselfAndIsCounted) {
  LinkByteRing ring;
  LinkStreamReceiver rx;
  Feed(ring, {0x05, 0x11, 0x22, 0x00});  // a code byte running past the end
  Feed(ring, Stuffed(CommandFrame(1)));
  Feed(ring, Bytes(200, 0xAA));  // longer than any frame
  Feed(ring, {0x00});
  Feed(ring, Stuffed(CommandFrame(2)));
  std::vector<Bytes> frames = Cycle(rx, ring);  // 289 bytes: more than one cycle's budget
  const std::vector<Bytes> next = Cycle(rx, ring);
  frames.insert(frames.end(), next.begin(), next.end());
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0], CommandFrame(1));
  EXPECT_EQ(frames[1], CommandFrame(2));
  EXPECT_EQ(rx.stats().dropped, 1u);
  EXPECT_EQ(rx.stats().oversize, 1u);
}

TEST(LinkStream, APayloadLongerThanTheBufferIsHandedOnCut) {
  LinkByteRing ring;
  LinkStreamReceiver rx;
  Bytes twice = CommandFrame(1);
  const Bytes again = CommandFrame(2);
  twice.insert(twice.end(), again.begin(), again.end());
  Feed(ring, Stuffed(twice));
  const std::vector<Bytes> frames = Cycle(rx, ring);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], Bytes(twice.begin(), twice.begin() + core::link::kReceiveBufferBytes));
  EXPECT_EQ(rx.stats().cut, 1u);
  core::link::CommandFrame decoded{};
  EXPECT_EQ(core::link::DecodeCommandFrame(frames[0].data(), frames[0].size(), decoded),
            core::link::FrameVerdict::kWrongSize);
}

TEST(LinkStream, BytesLostToAFullRingAreOneTransportFaultThenTheStreamResumes) {
  LinkByteRing ring;
  LinkStreamReceiver rx;
  Feed(ring, Bytes(LinkByteRing::kBytes, 0x41));  // fills the ring: no delimiter
  Feed(ring, {0x42, 0x43});                       // lost
  rx.StartCycle();
  std::uint8_t buffer[core::link::kReceiveBufferBytes];
  std::size_t size = 0;
  EXPECT_EQ(rx.Receive(ring, buffer, size), core::Status::kDataLoss);
  EXPECT_EQ(rx.stats().overruns, 1u);
  // The ring's bytes are an oversize frame; after its delimiter the stream is whole again.
  for (std::uint32_t c = 0; c <= LinkByteRing::kBytes / hal::mps2::kLinkRxBytesPerCycle; ++c) {
    EXPECT_TRUE(Cycle(rx, ring).empty());
  }
  Feed(ring, {0x00});
  Feed(ring, Stuffed(CommandFrame(3)));
  const std::vector<Bytes> frames = Cycle(rx, ring);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], CommandFrame(3));
  EXPECT_EQ(rx.stats().oversize, 1u);
  EXPECT_EQ(rx.stats().overruns, 1u);
}

}  // namespace
