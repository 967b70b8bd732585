// Errors caused by what the user handed us (a bad file, a bad option), as opposed to bugs.
// The CLI prints them as one line and exits with code 2.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace texmesh {

// What the user can set to get past an error: a library option, named by its field
// ("read.allowMissingTexture"), and what setting it does ("to use a flat material").
struct Remedy {
  std::string field;
  std::string effect;
};

// what() reads "<message> (set <field> <effect>)" when there is a remedy; a front end that spells
// options its own way (the CLI's flags) rebuilds the line from message() and remedy().
class UserError : public std::runtime_error {
 public:
  // `message`: one line, no trailing period; `remedy`: the option that would let the input through, if any.
  explicit UserError(const std::string& message, Remedy remedy = {})
      : std::runtime_error(remedy.field.empty() ? message : message + " (set " + remedy.field + " " + remedy.effect + ")"),
        message_(message),
        remedy_(std::move(remedy)) {}

  const std::string& message() const { return message_; }
  const Remedy& remedy() const { return remedy_; }

 private:
  std::string message_;
  Remedy remedy_;
};

// An error located in an input file: rendered "file:line: problem" (line omitted when 0).
class InputError : public UserError {
 public:
  InputError(std::string file, std::uint64_t line, std::string problem, Remedy remedy = {})
      : UserError(format(file, line, problem), std::move(remedy)), file_(std::move(file)), line_(line), problem_(std::move(problem)) {}

  const std::string& file() const { return file_; }
  std::uint64_t line() const { return line_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string format(const std::string& file, std::uint64_t line, const std::string& problem) {
    return line ? file + ":" + std::to_string(line) + ": " + problem : file + ": " + problem;
  }
  std::string file_;
  std::uint64_t line_;
  std::string problem_;
};

// A library option out of its range, named by its field ("tiles.quality"): what() reads
// "tiles.quality: <problem>"; a front end maps the field to its own spelling (the CLI's flag).
class OptionError : public UserError {
 public:
  OptionError(std::string field, std::string problem) : UserError(field + ": " + problem), field_(std::move(field)), problem_(std::move(problem)) {}
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string field_;
  std::string problem_;
};

// The user asked to stop (SIGINT/SIGTERM); long work checks for it between steps.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace texmesh
