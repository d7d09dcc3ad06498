// ann::writeRtnn / readRtnn (include/ann/rtnn_state.h): a network read back is
// the same network, bit for bit, with the same states and next id; corrupt
// bytes are a UserError, never a network breaking the RTNN rules.
#include <gtest/gtest.h>

#include <bit>
#include <functional>
#include <string>
#include <vector>

#include "ann/rtnn_state.h"
#include "annevo/error.h"
#include "test_rtnn_random.h"

namespace {

std::string bytesOf(const ann::RTNN& net) {
  annevo::StateWriter w;
  ann::writeRtnn(w, net);
  return w.bytes();
}

ann::RTNN readBack(const std::string& bytes) {
  annevo::StateReader r(bytes, "net.state");
  ann::RTNN net = ann::readRtnn(r);
  r.expectEnd();
  return net;
}

TEST(RtnnState, RandomNetworksReadBackBitExactWithStatesAndNextId) {
  annevo::Rng rng(17);
  for (int trial = 0; trial < 200; ++trial) {
    ann::RTNN net = rtnn_test::randomNet(rng);
    std::vector<double> in(net.incount()), out(net.outcount()), outCopy(net.outcount());
    for (double& x : in) x = rng.uniform(-1.0, 1.0);
    net.timestep(in, out);
    net.timestep(in, out);
    const ann::RTNN copy = readBack(bytesOf(net));
    ASSERT_TRUE(copy.sameNetwork(net)) << "trial " << trial;
    EXPECT_EQ(copy.nextId(), net.nextId());
    EXPECT_EQ(copy.checkInvariants(), "");
    ASSERT_EQ(copy.states().size(), net.states().size());
    for (std::size_t i = 0; i < net.states().size(); ++i)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(copy.states()[i]), std::bit_cast<std::uint64_t>(net.states()[i]));
    for (std::size_t i = 0; i < net.neuroncount(); ++i)
      EXPECT_EQ(copy.neurons()[i].activation, net.neurons()[i].activation);  // inputs' too
    ann::RTNN a = net, b = copy;
    for (int t = 0; t < 5; ++t) {
      a.timestep(in, out);
      b.timestep(in, outCopy);
      for (std::size_t o = 0; o < out.size(); ++o)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(out[o]), std::bit_cast<std::uint64_t>(outCopy[o]));
    }
    EXPECT_EQ(bytesOf(copy), bytesOf(net));
  }
}

TEST(RtnnState, ANetworkTruncatedAtEveryByteIsAUserError) {
  ann::RTNN net(2, 1, ann::Activation::Sigmoid);
  const int h = net.addHiddenNeuron(ann::Activation::Tanh, 0.25, 9);
  net.addLink(0, h, 0.5);
  net.addLink(h, 2, -1.5);
  net.addLink(h, h, 0.125);
  const std::string full = bytesOf(net);
  for (std::size_t n = 0; n < full.size(); ++n) {
    try {
      readBack(full.substr(0, n));
      FAIL() << "cut at " << n << " was accepted";
    } catch (const annevo::UserError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("net.state: corrupt state at byte ", 0), 0u) << e.what();
    }
  }
}

// The UserError message for the bytes `write` produces ("" if they are accepted).
std::string corruptMessage(const std::function<void(annevo::StateWriter&)>& write) {
  annevo::StateWriter w;
  write(w);
  try {
    readBack(w.bytes());
  } catch (const annevo::UserError& e) {
    return e.what();
  }
  return "";
}

TEST(RtnnState, NetworksBreakingTheRulesAreRefusedNamingWhatIsWrong) {
  // A link into an input (R1).
  EXPECT_NE(corruptMessage([](annevo::StateWriter& w) {
              w.tag("rtnn");
              w.count(1), w.count(1), w.i64(2), w.count(2);
              w.i64(0), w.u64(0), w.u64(1), w.f64(0.0);
              w.i64(1), w.u64(1), w.u64(1), w.f64(0.0);
              w.count(1), w.i64(1), w.i64(0), w.f64(1.0);
              w.f64(0.0), w.f64(0.0);
            }).find("found link 1 -> 0"),
            std::string::npos);
  // A hidden neuron where an output belongs.
  EXPECT_NE(corruptMessage([](annevo::StateWriter& w) {
              w.tag("rtnn");
              w.count(1), w.count(1), w.i64(2), w.count(2);
              w.i64(0), w.u64(0), w.u64(1), w.f64(0.0);
              w.i64(1), w.u64(2), w.u64(1), w.f64(0.0);
              w.count(0), w.f64(0.0), w.f64(0.0);
            }).find("expected neuron 1 to be output, found hidden"),
            std::string::npos);
  // An activation out of range.
  EXPECT_NE(corruptMessage([](annevo::StateWriter& w) {
              w.tag("rtnn");
              w.count(0), w.count(1), w.i64(1), w.count(1);
              w.i64(0), w.u64(1), w.u64(7), w.f64(0.0);
              w.count(0), w.f64(0.0);
            }).find("expected an activation from 0 to 3, found 7"),
            std::string::npos);
  // A next id not above a hidden id.
  EXPECT_NE(corruptMessage([](annevo::StateWriter& w) {
              w.tag("rtnn");
              w.count(0), w.count(1), w.i64(1), w.count(2);
              w.i64(0), w.u64(1), w.u64(1), w.f64(0.0);
              w.i64(5), w.u64(2), w.u64(1), w.f64(0.0);
              w.count(0), w.f64(0.0), w.f64(0.0);
            }).find("expected a next neuron id above every neuron id, found 1"),
            std::string::npos);
  // More neurons than the bytes can hold.
  EXPECT_NE(corruptMessage([](annevo::StateWriter& w) {
              w.tag("rtnn");
              w.count(0), w.count(1), w.i64(1), w.count(1000000);
            }).find("found 1000000"),
            std::string::npos);
}

}  // namespace
