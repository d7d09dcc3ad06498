// tasks::makeTask / taskNames / TaskOptions::validate (include/tasks/registry.h).
#include "tasks/registry.h"

#include <cmath>
#include <string>

#include "annevo/error.h"
#include "annevo/number_text.h"
#include "tasks/pole_balancing.h"
#include "tasks/xor.h"

namespace tasks {

void TaskOptions::validate() const {
  if (fitness != "steps" && fitness != "gruau")
    throw annevo::UserError("task option fitness = '" + fitness + "': expected 'steps' or 'gruau'");
  if (!std::isfinite(outputScale) || !(outputScale > 0.0))
    throw annevo::UserError("task option outputScale = " + annevo::numberText(outputScale) +
                            ": expected a finite number > 0");
  if (!std::isfinite(initialAngleRad))
    throw annevo::UserError("task option initialAngleRad: expected a finite angle in radians");
  if (successSteps == 0) throw annevo::UserError("task option successSteps = 0: expected at least 1");
  if (gruauMinGeneralization < 0 || gruauMinGeneralization > static_cast<int>(PoleBalancingTask::kGeneralizationStarts))
    throw annevo::UserError("task option gruauMinGeneralization = " + std::to_string(gruauMinGeneralization) +
                            ": expected 0 to 625");
  if (netStepsPerAction < 1 || netStepsPerAction > 100)
    throw annevo::UserError("task option netStepsPerAction = " + std::to_string(netStepsPerAction) +
                            ": expected 1 to 100 network timesteps per action");
}

std::vector<std::string> taskNames() { return {"spv", "spnv", "dpv", "dpnv", "xor"}; }

std::unique_ptr<Task> makeTask(const std::string& name, const TaskOptions& options) {
  if (name == "spv") return std::make_unique<PoleBalancingTask>(1, true, options);
  if (name == "spnv") return std::make_unique<PoleBalancingTask>(1, false, options);
  if (name == "dpv") return std::make_unique<PoleBalancingTask>(2, true, options);
  if (name == "dpnv") return std::make_unique<PoleBalancingTask>(2, false, options);
  if (name == "xor") return std::make_unique<XorTask>();
  std::string known;
  for (const std::string& n : taskNames()) known += (known.empty() ? "" : ", ") + n;
  throw annevo::UserError("unknown task '" + name + "': expected one of " + known);
}

}  // namespace tasks
