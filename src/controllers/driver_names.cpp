// controllers::DriverConfig::neuronNames — the sensor or actuator behind every
// network input and output (ann_driver.h), for .dot files and pictures.
#include <set>
#include <string>
#include <vector>

#include "controllers/ann_driver.h"

namespace controllers {

namespace {

// Sensor names come from scenario files: keep them printable, without the
// characters a neuron name may not hold, and short enough.
std::string cleaned(const std::string& text) {
  std::string out;
  for (unsigned char c : text) out += (c < 0x20 || c == 0x7f || c == '"' || c == '\\') ? '_' : static_cast<char>(c);
  if (out.size() > 56) out.resize(56);
  return out.empty() ? std::string("_") : out;
}

std::vector<std::string> foodSectorNames(std::size_t sectors) {
  if (sectors == 1) return {"food"};
  if (sectors == 2) return {"food.left", "food.right"};
  if (sectors == 3) return {"food.left", "food.centre", "food.right"};
  std::vector<std::string> names;
  for (std::size_t k = 0; k < sectors; ++k) names.push_back("food" + std::to_string(k));
  return names;
}

}  // namespace

ann::NeuronNames DriverConfig::neuronNames() const {
  ann::NeuronNames names;
  names.outputs = {"wheel.left", "wheel.right"};
  for (const InputGroup& g : inputs) {
    const std::string source = cleaned(g.name.substr(0, g.name.find(':')));  // the sensor's name
    switch (g.kind) {
      case InputGroup::Kind::Bias:
        names.inputs.push_back("bias");
        break;
      case InputGroup::Kind::Food:
        for (std::string& n : foodSectorNames(g.count)) names.inputs.push_back(std::move(n));
        break;
      case InputGroup::Kind::Sensor:
        if (g.index) {
          names.inputs.push_back(source + std::to_string(*g.index));
        } else {
          for (std::size_t k = 0; k < g.count; ++k) names.inputs.push_back(source + std::to_string(k));
        }
        break;
    }
  }
  // A group listed twice ("ir,ir:3") names a value twice: later ones get #2, #3.
  std::set<std::string> seen(names.outputs.begin(), names.outputs.end());
  for (std::string& n : names.inputs) {
    std::string unique = n;
    for (int k = 2; !seen.insert(unique).second; ++k) unique = n + "#" + std::to_string(k);
    n = unique;
  }
  return names;
}

}  // namespace controllers
