#pragma once
// The outputs a case can ask for, by the name of their table, [output.NAME]. Each is read from
// its table into the factory of its observer, which the run calls with the folder its files go
// to. A new output: one observer (src/talus/output/), and in outputs.cpp its reader and one
// line in the list of outputs.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "talus/engine/observer.hpp"
#include "talus/io/toml_reader.hpp"

namespace talus::config {

struct Case;

// Where an output's files go, and whether the run resumes (a writer then leaves its files as
// they are until its checkpointed state is restored).
struct OutputPlace {
  std::filesystem::path dir;
  bool resuming = false;
  // A bead's height above the base, for outputs that measure heights (a chute's; empty: z).
  std::function<double(const core::Vec3&)> height;
};

struct Output {
  std::string name;  // NAME of [output.NAME]; the observer's name, which checkpoints keep
  std::function<std::unique_ptr<engine::Observer>(const OutputPlace&)> make;
};

// The sub-tables of [output] into c.outputs, in the order of the list; a name that is not in
// the list is refused, naming the closest one.
void read_outputs(io::TableReader& output, Case& c);
// The [[fields]] entries into c.outputs: coarse-grained fields of a chute case.
void read_fields(io::TableReader& root, Case& c);
// The outputs every case of its kind gets when its file does not ask otherwise: segregation and
// energy over time ([output.segregation]) for a case of two species or more, and the walls'
// loads over time ([output.walls]) for a case with [[walls]].
void add_default_outputs(Case& c);

}  // namespace talus::config
