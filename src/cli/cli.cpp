// The shared command-line pieces (cli.h).
#include "cli.h"

#include <exception>
#include <iostream>
#include <sstream>

#include "annevo/error.h"

namespace annevo::cli {

std::string terminalSafe(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (unsigned char c : text) {
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

int runMain(const std::string& program, CLI::App& app, int argc, char** argv, const std::function<int()>& run) {
  auto report = [&](const std::string& message) {
    std::cout.flush();
    std::cerr << program << ": " << terminalSafe(message) << "\n";
  };
  try {
    app.parse(argc, argv);
    return run ? run() : 0;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::Success&) {
    return 0;  // e.g. a command that runs on another MPI rank only (annevo)
  } catch (const CLI::ParseError& e) {
    // A bad flag is a user's mistake like any other: CLI11's message, exit 2.
    std::ostringstream out, err;
    app.exit(e, out, err);
    std::cout << terminalSafe(out.str());
    std::cerr << terminalSafe(err.str());
    return kExitUserError;
  } catch (const UserError& e) {
    report(e.what());
    return kExitUserError;
  } catch (const std::bad_alloc&) {
    report("out of memory; expected a smaller problem (fewer runs, robots or a smaller file)");
    return kExitInternalError;
  } catch (const std::exception& e) {
    report(std::string("internal error: ") + e.what());
    return kExitInternalError;
  }
}

CLI::Validator fileName() {
  return CLI::Validator(
      [](std::string& value) {
        return value.empty() ? std::string("empty name; expected a file or folder name") : std::string();
      },
      "", "FILE");
}

std::string Flags::flagName(const std::string& name) {
  ParamOrigin flags;
  flags.flags = true;
  return flags.display(name);
}

Flags::Flags(CLI::App& app, std::vector<ParamSpec> specs) : specs_(std::move(specs)) {
  for (const ParamSpec& spec : specs_) {
    std::string help = spec.description;
    const bool numeric = spec.type == ParamType::Int || spec.type == ParamType::Real || spec.type == ParamType::Seed;
    if (!spec.required || numeric)
      help += " (" + (spec.required ? std::string() : "default: " + spec.defaultText()) +
              (numeric ? std::string(spec.required ? "" : "; ") + "allowed: " + spec.allowedText() : std::string()) +
              ")";
    CLI::Option* o = app.add_option(flagName(spec.name), text_[spec.name], help);
    o->type_name(spec.typeName() == "choice" ? spec.allowedText() : spec.typeName());
    if (spec.required) o->required();
    options_[spec.name] = o;
  }
}

ParamMap Flags::given() const {
  ParamMap out;
  for (const auto& [name, option] : options_)
    if (option->count() > 0) out[name] = text_.at(name);
  return out;
}

ParamSet Flags::parse() const {
  ParamOrigin origin;
  origin.flags = true;
  origin.noun = "";
  return parseParams(specs_, given(), origin);
}

}  // namespace annevo::cli
