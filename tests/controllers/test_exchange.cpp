// Genome exchange between robots (docs/swarm-evolution.md): networks as bytes,
// chunks over a range-and-bearing device, and RobotController's exchange with
// its migrations.csv in scenarios with libann.so loaded.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "controller_test_util.h"
#include "controllers/genome_exchange.h"

namespace fs = std::filesystem;

namespace {

using controllers::chunkMessage;
using controllers::decodeExchange;
using controllers::encodeExchange;
using controllers::ExchangedNetwork;
using controllers::Reassembler;

ann::RTNN sampleNet() {
  ann::RTNN net(3, 2, ann::Activation::Tanh);
  const int h = net.addHiddenNeuron(ann::Activation::Sigmoid, 0.25, 123456789);
  net.addLink(0, h, 0.5);
  net.addLink(h, h, -1.25);
  net.addLink(h, 3, 2.0);
  net.addLink(2, 4, -0.1);
  net.setTheta(4, 0.75);
  return net;
}

TEST(GenomeExchange, ANetworkSurvivesTheWireWithItsIdsAndFloatWeights) {
  const ExchangedNetwork sent{sampleNet(), 3.5, 42};
  const std::vector<std::uint8_t> bytes = encodeExchange(sent);
  EXPECT_EQ(bytes.size(), 8u + 4 + 2 + 4 + 2 * 5 + 9 + 4 * 8);
  const std::optional<ExchangedNetwork> got = decodeExchange(bytes);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->fitness, 3.5);
  EXPECT_EQ(got->age, 42u);
  ASSERT_TRUE(got->net.hasNeuron(123456789));
  EXPECT_EQ(got->net.neuron(123456789).activation, ann::Activation::Sigmoid);
  EXPECT_EQ(got->net.neuron(4).theta, 0.75);
  EXPECT_EQ(got->net.weight(123456789, 123456789), -1.25);
  EXPECT_EQ(got->net.weight(2, 4), static_cast<double>(-0.1f));  // weights travel as 32-bit floats
  EXPECT_EQ(got->net.linkcount(), 4u);
}

TEST(GenomeExchange, BytesThatAreNoNetworkAreRefused) {
  std::vector<std::uint8_t> bytes = encodeExchange({sampleNet(), 1.0, 1});
  EXPECT_FALSE(decodeExchange(std::span(bytes).first(bytes.size() - 1)));  // truncated
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_FALSE(decodeExchange(longer));  // trailing bytes
  std::vector<std::uint8_t> badLink = bytes;
  badLink[badLink.size() - 8] = 200;  // the last link's source: no such neuron
  EXPECT_FALSE(decodeExchange(badLink));
  std::vector<std::uint8_t> intoInput = bytes;
  intoInput[intoInput.size() - 6] = 0;  // the last link's target: an input (rule R1)
  EXPECT_FALSE(decodeExchange(intoInput));
  EXPECT_FALSE(decodeExchange(std::vector<std::uint8_t>(10, 0)));
}

TEST(GenomeExchange, ChunksGoTogetherOnlyWhenAllArriveInOrder) {
  const std::vector<std::uint8_t> message = encodeExchange({sampleNet(), 2.0, 7});
  const std::uint8_t id = controllers::senderId("r1");
  const auto chunks = chunkMessage(message, 10, 5, id);
  // 4 data bytes per 10-byte packet, after the 2-byte length.
  ASSERT_EQ(chunks.size(), (message.size() + 2 + 3) / 4);
  for (const auto& c : chunks) EXPECT_LE(c.size(), 10u);

  Reassembler all;
  std::optional<std::vector<std::uint8_t>> got;
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    std::vector<std::uint8_t> padded = chunks[k];
    padded.resize(10, 0);  // the device pads to its size
    got = all.add("r1", padded);
    EXPECT_EQ(got.has_value(), k + 1 == chunks.size());
  }
  EXPECT_EQ(*got, message);
  EXPECT_EQ(all.dropped(), 0u);

  // One chunk lost: the message is dropped, and the next one still arrives.
  Reassembler lossy;
  for (std::size_t k = 0; k < chunks.size(); ++k)
    if (k != 2) EXPECT_FALSE(lossy.add("r1", chunks[k]));
  EXPECT_EQ(lossy.dropped(), 1u);
  for (const auto& c : chunks) got = lossy.add("r1", c);
  EXPECT_EQ(*got, message);

  // A tick without a packet from the sender (out of range or sight) drops it.
  Reassembler gap;
  gap.add("r1", chunks[0]);
  gap.endTick({"r7"});
  for (std::size_t k = 1; k < chunks.size(); ++k) EXPECT_FALSE(gap.add("r1", chunks[k]));
  EXPECT_EQ(gap.dropped(), 1u);

  // A corrupted byte fails the CRC; chunks under another sender's name too.
  Reassembler corrupt;
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    std::vector<std::uint8_t> c = chunks[k];
    if (k == 1) c.back() ^= 0x10;
    EXPECT_FALSE(corrupt.add("r1", c));
  }
  EXPECT_EQ(corrupt.dropped(), 1u);
  Reassembler wrongId;
  for (const auto& c : chunks) EXPECT_FALSE(wrongId.add("r2", c));

  // Too large for 255 chunks of this device: not sent at all.
  EXPECT_TRUE(chunkMessage(std::vector<std::uint8_t>(2000, 1), 10, 1, id).empty());
  EXPECT_TRUE(chunkMessage(message, 6, 1, id).empty());  // no room beyond the header
}

// Two e-pucks evolving with gnarl-island, exchange on; `map` goes into <Map>.
std::string pair(int bytes, const std::string& map = "", const std::string& accept = "always") {
  std::string xml = "<Scenario><World timeStep=\"0.01\"/><Map width=\"0.8\" length=\"0.6\">" + map + "</Map>";
  const char* pos[2][2] = {{"-0.2", "0"}, {"0.2", "0"}};
  for (int i = 0; i < 2; ++i)
    xml += "<Robot type=\"epuck\" name=\"r" + std::to_string(i) + "\" x=\"" + pos[i][0] + "\" y=\"" + pos[i][1] +
           "\" yaw=\"" + (i ? "180" : "0") + "\"><Sensor type=\"infrared\" name=\"ir\"/>" +
           "<Sensor type=\"range-and-bearing\" range=\"0.8\" bytes=\"" + std::to_string(bytes) + "\"/></Robot>";
  for (int i = 0; i < 2; ++i)
    xml += "<Controller name=\"c" + std::to_string(i) + "\" type=\"Plugin:" + std::string(ANN_PLUGIN) +
           "\" class=\"RobotController\" robotToControl=\"r" + std::to_string(i) +
           "\"><Param name=\"algorithm\" value=\"gnarl-island\"/><Param name=\"PopulationSize\" value=\"4\"/>"
           "<Param name=\"ticksPerDriver\" value=\"20\"/><Param name=\"savePng\" value=\"false\"/>"
           "<Param name=\"exchange\" value=\"true\"/><Param name=\"exchangeInterval\" value=\"1\"/>"
           "<Param name=\"exchangeAccept\" value=\"" + accept + "\"/></Controller>";
  return xml + "</Scenario>";
}

struct Migration {
  double time;
  std::string sender, receiver;
  double distance, fitness;
  int taken;
};

std::vector<Migration> migrations(const std::string& dir, std::string* header = nullptr) {
  std::istringstream in(ctest::readFile(dir + "/migrations.csv"));
  std::string line;
  std::getline(in, line);
  if (header) *header = line;
  std::vector<Migration> rows;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    Migration m;
    std::string cell;
    std::getline(f, cell, ',');
    m.time = std::stod(cell);
    std::getline(f, m.sender, ',');
    std::getline(f, m.receiver, ',');
    std::getline(f, cell, ',');
    m.distance = std::stod(cell);
    std::getline(f, cell, ',');
    m.fitness = std::stod(cell);
    std::getline(f, cell, ',');
    m.taken = std::stoi(cell);
    rows.push_back(m);
  }
  return rows;
}

std::vector<Migration> runPair(const std::string& name, const std::string& xml, long long ticks) {
  const std::string dir = ctest::freshDir(name);
  auto s = ctest::simulate(xml, dir);
  s->run(ticks);
  s.reset();
  return migrations(dir);
}

TEST(GenomeExchange, TwoRobotsInRangeExchangeAndLogEveryMigration) {
  const std::string dir = ctest::freshDir("exchange_pair");
  auto s = ctest::simulate(pair(64), dir);
  // The header is written before the first tick.
  std::string header;
  EXPECT_TRUE(migrations(dir, &header).empty());
  EXPECT_EQ(header, "time,sender,receiver,distance,senderFitness,taken");
  s->run(400);
  s.reset();
  const std::vector<Migration> rows = migrations(dir);
  int taken[2] = {0, 0};
  for (const Migration& m : rows) {
    EXPECT_NE(m.sender, m.receiver);
    EXPECT_GT(m.distance, 0.0);
    EXPECT_LE(m.distance, 0.8);
    EXPECT_GT(m.time, 0.2);  // after the first evaluation (20 ticks), the first best exists
    if (m.taken) ++taken[m.receiver == "r1"];
  }
  EXPECT_GT(taken[0], 0);
  EXPECT_GT(taken[1], 0);

  // exchangeAccept=never: heard and logged, never taken.
  const auto never = runPair("exchange_never", pair(64, "", "never"), 400);
  ASSERT_FALSE(never.empty());
  for (const Migration& m : never) EXPECT_EQ(m.taken, 0);
}

// robot -> (time, fitness) of its evaluations, from DIR/CONTROLLER/evaluations.csv.
std::vector<std::pair<double, double>> evaluations(const std::string& dir, const std::string& controller) {
  std::istringstream in(ctest::readFile(dir + "/" + controller + "/evaluations.csv"));
  std::string line;
  std::getline(in, line);  // robot,evaluation,generation,phase,fitness,neurons,links,time
  std::vector<std::pair<double, double>> out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream f(line);
    for (std::string cell; std::getline(f, cell, ',');) cells.push_back(cell);
    out.emplace_back(std::stod(cells.at(7)), std::stod(cells.at(4)));
  }
  return out;
}

TEST(GenomeExchange, AcceptBestTakesOnlyNetworksAboveTheReceiversBestSoFar) {
  const std::string dir = ctest::freshDir("exchange_accept_best");
  auto s = ctest::simulate(pair(64, "", "best"), dir);
  s->run(1200);
  s.reset();
  const std::vector<Migration> rows = migrations(dir);
  const std::map<std::string, std::vector<std::pair<double, double>>> evals = {
      {"r0", evaluations(dir, "c0")}, {"r1", evaluations(dir, "c1")}};
  // The receiver's best evaluation that ended before (strictly) or by time t.
  auto bestBy = [&](const std::string& robot, double t, bool strict) {
    double best = -std::numeric_limits<double>::infinity();
    for (const auto& [time, f] : evals.at(robot))
      if (strict ? time < t - 1e-9 : time <= t + 1e-9) best = std::max(best, f);
    return best;
  };
  // Fitness in the log is printed in full (numberText), so the comparisons are exact, up to an
  // evaluation that ends on the tick the network arrives (hence strict and not strict). A network
  // above the receiver's best may still be refused by the algorithm (GNARL's inbox is full).
  int taken = 0, belowBest = 0;
  for (const Migration& m : rows) {
    if (m.taken) {
      ++taken;
      EXPECT_GT(m.fitness, bestBy(m.receiver, m.time, true)) << m.receiver << " at " << m.time;
    }
    if (m.fitness <= bestBy(m.receiver, m.time, false)) ++belowBest;
  }
  // Both happen: networks above the robot's own best are taken, networks below it are heard
  // and refused, and exchangeAccept=better (above the last evaluation) takes more.
  EXPECT_GT(taken, 0);
  EXPECT_GT(belowBest, 0);
  const auto better = runPair("exchange_accept_better", pair(64, "", "better"), 1200);
  int takenBetter = 0;
  for (const Migration& m : better) takenBetter += m.taken;
  EXPECT_GT(takenBetter, taken);
}

TEST(GenomeExchange, AWallBetweenTheRobotsBlocksIt) {
  const auto rows = runPair("exchange_wall", pair(64, "<Box x=\"0\" y=\"0\" sx=\"0.02\" sy=\"0.6\" sz=\"0.1\"/>"), 400);
  EXPECT_TRUE(rows.empty());
}

TEST(GenomeExchange, ASmallDeviceTakesSeveralTicksPerNetwork) {
  // 64 bytes a tick: a random GNARL net (>= 85 bytes) in 2-4 ticks; 8 bytes a
  // tick: 2 data bytes per chunk, over 40 ticks.
  const auto wide = runPair("exchange_wide", pair(64), 300);
  const auto narrow = runPair("exchange_narrow", pair(8), 300);
  ASSERT_FALSE(wide.empty());
  ASSERT_FALSE(narrow.empty());
  EXPECT_GE(narrow.front().time - wide.front().time, 0.4);
  // Networks heard: far fewer over the narrow device.
  EXPECT_LT(narrow.size() * 5, wide.size());
}

TEST(GenomeExchange, ExchangeNeedsARangeAndBearingDevice) {
  const std::string xml =
      "<Scenario><World timeStep=\"0.01\"/><Map width=\"0.6\" length=\"0.6\"/><Robot type=\"epuck\" name=\"r0\"/>"
      "<Controller name=\"c0\" type=\"Plugin:" +
      std::string(ANN_PLUGIN) +
      "\" class=\"RobotController\" robotToControl=\"r0\">\n<Param name=\"exchange\" value=\"true\"/></Controller>"
      "</Scenario>";
  try {
    ctest::simulate(xml, "");
    FAIL() << "accepted";
  } catch (const annevo::UserError& e) {
    EXPECT_NE(std::string(e.what()).find("range-and-bearing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exchange"), std::string::npos) << e.what();
  }
}

// scripts/swarm_exchange_variant.sh's variants of scenarios/swarm_exchange.xml
// (docs/results/swarm.md compares them) differ from the shipped file only in
// the lines their names say, once per controller, and all load.
std::string runScript(const std::string& mode) {
  const std::string command = std::string(ANNEVO_SOURCE_DIR) + "/scripts/swarm_exchange_variant.sh " + mode;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {};
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  EXPECT_EQ(pclose(pipe), 0) << command;
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string param(const std::string& name, const std::string& value) {
  return "    <Param name=\"" + name + "\" value=\"" + value + "\"/>";
}

TEST(GenomeExchange, TheSwarmScenarioVariantsDifferOnlyInTheirSwitches) {
  const std::string shipped = ctest::readFile(std::string(ANNEVO_SOURCE_DIR) + "/scenarios/swarm_exchange.xml");
  EXPECT_EQ(runScript("on"), shipped);
  const std::vector<std::string> a = lines(shipped);
  // mode -> the shipped line and its replacement, each once per controller
  const std::map<std::string, std::map<std::string, std::string>> changes = {
      {"off", {{param("exchange", "true"), param("exchange", "false")}}},
      {"better", {{param("exchangeAccept", "best"), param("exchangeAccept", "better")}}},
      {"every5s",
       {{param("exchangeAccept", "best"), param("exchangeAccept", "better")},
        {param("exchangeInterval", "3000"), param("exchangeInterval", "500")}}},
  };
  const std::string dir = std::string(ANNEVO_SOURCE_DIR) + "/scenarios";
  for (const auto& [mode, replaced] : changes) {
    const std::string variant = runScript(mode);
    const std::vector<std::string> b = lines(variant);
    ASSERT_EQ(a.size(), b.size()) << mode;
    std::map<std::string, int> count;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i] == b[i]) continue;
      const auto it = replaced.find(a[i]);
      ASSERT_NE(it, replaced.end()) << mode << " line " << i + 1 << ": " << a[i];
      EXPECT_EQ(b[i], it->second) << mode << " line " << i + 1;
      ++count[a[i]];
    }
    for (const auto& [line, _] : replaced) EXPECT_EQ(count[line], 10) << mode << ": " << line;  // one per controller
    sim::GetConfig config;
    config.parseString(variant, "swarm_exchange.xml", dir);
    EXPECT_EQ(config.scenario().robots.size(), 10u) << mode;
  }
  sim::GetConfig config;
  config.parseString(shipped, "swarm_exchange.xml", dir);
  EXPECT_EQ(config.scenario().robots.size(), 10u);
}

}  // namespace
