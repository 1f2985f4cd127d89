#pragma once

// Internal to the scenario format (not part of the public API): its field tables. Every struct
// that a scenario file holds as a map has one table, a list of Field entries in the order that
// messages list the keys. An entry names its key once and says whether a map must have it, how
// it is read and how (and when) it is written; CheckKeys, ParseFields and SaveFields walk the
// table, so the allowed keys, the parse and the save of a key come from that one entry (the idea
// of Drake's Serialize(Archive*) visitors). The tables live with their sections:
// scenario_cell.cc (grid, objects), scenario_robots.cc (robots), scenario_cases.cc (cases),
// scenario_agent.cc (agent), scenario_settings.cc (faults, unmodelled, observer) and scenario.cc
// (the top level).

#include <algorithm>
#include <array>
#include <cstddef>
#include <functional>
#include <initializer_list>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "scenarios/scenario.h"
#include "scenarios/scenario_yaml.h"

namespace ecaif::scenarios::internal {

// When a key must be in its map.
enum class Need {
  kOptional,      // read when present
  kRequired,      // a file's map must have it; a patch (override, extending file) may omit it
  kAlways,        // every map must have it, a patch's too
  kRequiredRead,  // as kRequired, but a patch's reader runs even when it is absent (and fails)
  kRead,          // the reader always runs, present or not (it reads several keys together)
};

// What a field's reader may need besides its value: the scenario read so far and where in it.
// Each table's readers use the members that their section fills.
struct Env {
  // The whole parse (top level).
  ParseState* state = nullptr;
  // The scenario read so far.
  const Scenario* scenario = nullptr;
  // Robots and postures: index of the robot being read and every robot's name, in order.
  int robot = -1;
  const std::vector<std::string>* robot_names = nullptr;
  // Postures in a file: the postures listed before this one, and the path of their list.
  const std::vector<Posture>* earlier_postures = nullptr;
  std::string list_path;
  // Grid points: the names and aliases of the points before this one.
  std::set<std::string>* point_names = nullptr;
  // Cases: which robots' postures and objects' starts the case names.
  std::vector<bool>* explicit_posture = nullptr;
  std::vector<bool>* explicit_start = nullptr;
};

// One key of a map being read.
struct KeyIn {
  // Where the map came from.
  const Context& ctx;
  // The map that holds the key, and its path in messages.
  const YAML::Node& map;
  const std::string& map_path;
  // map[key]: undefined when absent (only Need::kRequiredRead and kRead readers see that).
  YAML::Node value;
  // The key's path in messages, e.g. "grid.tolerance".
  std::string path;
};

// One key of a map: its name, whether a map must have it, its reader and its writer.
template <typename T>
struct Field {
  // Reads k.value into *x. Empty: the key is read by another entry's reader.
  using Parse = std::function<void(const KeyIn& k, Env& env, T* x)>;
  // Writes the value of the key (the emitter has written the key). Empty: never written.
  using Save = std::function<void(YAML::Emitter& out, const T& x, const Scenario& s)>;
  // Whether the key is written. Empty: always.
  using Saved = std::function<bool(const T& x, const Scenario& s)>;
  // Whether a and b have the same value of the key. Empty: not compared (Same is false).
  using Equal = std::function<bool(const T& a, const T& b)>;

  // The key, as the file spells it.
  const char* key = "";
  // Whether a map must have it.
  Need need = Need::kOptional;
  // Its reader, its writer, and when it is written.
  Parse parse;
  Save save;
  Saved saved;
  // Its comparison (Same).
  Equal equal;
  // Keys are read in table order stably sorted by parse_rank: a key of a higher rank is read
  // after every key of a lower one (cases after the robots, objects and points they name; the
  // other ranks keep the order in which the format has always checked its keys, which decides
  // the message when a map has several problems). Keys are written likewise by save_rank (the
  // order of the saved file).
  int parse_rank = 0;
  int save_rank = 0;

  // Returns this entry written only when `when` holds.
  Field When(Saved when) const {
    Field f = *this;
    f.saved = std::move(when);
    return f;
  }
  // Returns this entry compared by `equal`.
  Field Compared(Equal equal_values) const {
    Field f = *this;
    f.equal = std::move(equal_values);
    return f;
  }
  // Returns this entry read at rank `rank`.
  Field ParseRank(int rank) const {
    Field f = *this;
    f.parse_rank = rank;
    return f;
  }
  // Returns this entry written at rank `rank`.
  Field SaveRank(int rank) const {
    Field f = *this;
    f.save_rank = rank;
    return f;
  }
};

// Returns an entry from its parts.
template <typename T>
Field<T> Custom(const char* key, Need need, typename Field<T>::Parse parse,
                typename Field<T>::Save save) {
  Field<T> f;
  f.key = key;
  f.need = need;
  f.parse = std::move(parse);
  f.save = std::move(save);
  return f;
}

// How a value of type V is read and written.
template <typename V>
struct Codec {
  // Returns the value of `node`, failing with `path` in the message.
  std::function<V(const Context& ctx, const YAML::Node& node, const std::string& path)> read;
  // Writes the value.
  std::function<void(YAML::Emitter& out, const V& value)> write;
};

// A finite number (written shortest, FormatDouble).
inline Codec<double> Real() {
  return {[](const Context& ctx, const YAML::Node& node, const std::string& path) {
            return ReadDouble(ctx, node, path);
          },
          [](YAML::Emitter& out, const double& v) { out << FormatDouble(v); }};
}

// A finite number between lo and hi, each end open or closed.
inline Codec<double> RealIn(double lo, bool lo_open, double hi, bool hi_open) {
  return {[=](const Context& ctx, const YAML::Node& node, const std::string& path) {
            return ReadDoubleIn(ctx, node, path, lo, lo_open, hi, hi_open);
          },
          [](YAML::Emitter& out, const double& v) { out << FormatDouble(v); }};
}

// A probability, [0, 1].
inline Codec<double> Probability() { return RealIn(0.0, false, 1.0, false); }

// An integer in [lo, hi].
inline Codec<int> Integer(int lo, int hi) {
  return {[=](const Context& ctx, const YAML::Node& node, const std::string& path) {
            return ReadInt(ctx, node, path, lo, hi);
          },
          [](YAML::Emitter& out, const int& v) { out << v; }};
}

// true or false.
inline Codec<bool> Boolean() {
  return {[](const Context& ctx, const YAML::Node& node, const std::string& path) {
            return ReadBool(ctx, node, path);
          },
          [](YAML::Emitter& out, const bool& v) { out << v; }};
}

// Free text.
inline Codec<std::string> Text() {
  return {[](const Context& ctx, const YAML::Node& node, const std::string& path) {
            return ReadString(ctx, node, path);
          },
          [](YAML::Emitter& out, const std::string& v) { out << v; }};
}

// A name (ReadName).
inline Codec<std::string> Name() {
  return {[](const Context& ctx, const YAML::Node& node, const std::string& path) {
            return ReadName(ctx, node, path);
          },
          [](YAML::Emitter& out, const std::string& v) { out << v; }};
}

// A path, made absolute against the scenario file's folder.
inline Codec<std::string> Path() {
  return {[](const Context& ctx, const YAML::Node& node, const std::string& path) {
            return ResolvePath(ctx, ReadString(ctx, node, path));
          },
          [](YAML::Emitter& out, const std::string& v) { out << v; }};
}

// A list of exactly N numbers (written as a flow list).
template <std::size_t N>
Codec<std::array<double, N>> Numbers() {
  return {
      [](const Context& ctx, const YAML::Node& node, const std::string& path) {
        return ReadFixed<N>(ctx, node, path);
      },
      [](YAML::Emitter& out, const std::array<double, N>& v) { EmitNumbers(out, v.data(), N); }};
}

// Three edge lengths of a box, m, each in (0, 1] (written as a flow list).
inline Codec<std::array<double, 3>> EdgeLengths() {
  return {
      [](const Context& ctx, const YAML::Node& node, const std::string& path) {
        const std::array<double, 3> edges = ReadFixed<3>(ctx, node, path);
        for (double edge : edges) {
          if (!(edge > 0 && edge <= 1.0)) {
            Fail(ctx, node,
                 "expected three edge lengths in (0, 1] m for " + path + ", found " +
                     FormatDouble(edge));
          }
        }
        return edges;
      },
      [](YAML::Emitter& out, const std::array<double, 3>& v) { EmitNumbers(out, v.data(), 3); }};
}

// Returns the entry of a member read and written by `codec` (and compared by ==).
template <typename T, typename V>
Field<T> Member(const char* key, Need need, V T::*member, Codec<V> codec) {
  return Custom<T>(
             key, need,
             [member, read = codec.read](const KeyIn& k, Env&, T* x) {
               x->*member = read(k.ctx, k.value, k.path);
             },
             [member, write = codec.write](YAML::Emitter& out, const T& x, const Scenario&) {
               write(out, x.*member);
             })
      .Compared([member](const T& a, const T& b) { return a.*member == b.*member; });
}

// Returns the entry of the `name` of an element of a named list (robots, objects, cases): a
// name (ReadName) that only a file gives, since an override or an extending file selects the
// element by it.
template <typename T>
Field<T> ListName(std::string T::*member) {
  return Custom<T>(
      "name", Need::kRequired,
      [member](const KeyIn& k, Env&, T* x) {
        if (k.ctx.partial) {
          Fail(k.ctx, k.value,
               "expected " + k.path + " to come from the file only, found an override");
        }
        x->*member = ReadName(k.ctx, k.value, k.path);
      },
      [member](YAML::Emitter& out, const T& x, const Scenario&) { out << x.*member; });
}

// A table: the entries of one map, in the order that messages list its keys.
template <typename T>
using Fields = std::vector<Field<T>>;

// Returns the tables `parts` one after the other, in order: a table written as groups of keys.
template <typename T>
Fields<T> Joined(std::initializer_list<Fields<T>> parts) {
  Fields<T> fields;
  for (const Fields<T>& part : parts) fields.insert(fields.end(), part.begin(), part.end());
  return fields;
}

// Returns the entries of `fields` from index `first` on, stably sorted by `rank`.
template <typename T>
std::vector<const Field<T>*> Ordered(const Fields<T>& fields, std::size_t first,
                                     int Field<T>::*rank) {
  std::vector<const Field<T>*> order;
  for (std::size_t i = first; i < fields.size(); ++i) order.push_back(&fields[i]);
  std::stable_sort(order.begin(), order.end(),
                   [rank](const Field<T>* a, const Field<T>* b) { return a->*rank < b->*rank; });
  return order;
}

// Checks that `node` is a map whose keys are distinct keys of fields[first..] (CheckMap).
template <typename T>
void CheckKeys(const Context& ctx, const YAML::Node& node, const std::string& path,
               const Fields<T>& fields, std::size_t first = 0) {
  std::vector<std::string> allowed;
  for (std::size_t i = first; i < fields.size(); ++i) allowed.emplace_back(fields[i].key);
  CheckMap(ctx, node, path, allowed);
}

// Reads the keys of fields[first..] from the map `node` (already checked by CheckKeys) into *x,
// failing on a missing key that the map must have. `path` names the map in messages; a key's
// path is prefix.KEY (KEY when prefix is empty: the top level).
template <typename T>
void ParseFields(const Context& ctx, const YAML::Node& node, const std::string& path,
                 const std::string& prefix, const Fields<T>& fields, Env& env, T* x,
                 std::size_t first = 0) {
  for (const Field<T>* f : Ordered(fields, first, &Field<T>::parse_rank)) {
    const YAML::Node value = node[f->key];
    if (!value.IsDefined()) {
      const bool required =
          f->need == Need::kAlways ||
          (!ctx.partial && (f->need == Need::kRequired || f->need == Need::kRequiredRead));
      if (required) {
        Fail(ctx, node, "expected key '" + std::string(f->key) + "' in " + path + ", found none");
      }
      if (f->need != Need::kRead && f->need != Need::kRequiredRead) continue;
    }
    if (!f->parse) continue;
    f->parse(KeyIn{ctx, node, path, value, prefix.empty() ? f->key : prefix + "." + f->key}, env,
             x);
  }
}

// CheckKeys, then ParseFields with prefix = path.
template <typename T>
void ReadMap(const Context& ctx, const YAML::Node& node, const std::string& path,
             const Fields<T>& fields, Env& env, T* x, std::size_t first = 0) {
  CheckKeys(ctx, node, path, fields, first);
  ParseFields(ctx, node, path, path, fields, env, x, first);
}

// Returns true when a and b have the same value of every key of the table (false when an entry
// has no comparison).
template <typename T>
bool Same(const Fields<T>& fields, const T& a, const T& b) {
  return std::all_of(fields.begin(), fields.end(),
                     [&](const Field<T>& f) { return f.equal && f.equal(a, b); });
}

// Writes x as a map (a flow map when `flow`): each key that has a writer and is written, in
// table order stably sorted by save_rank.
template <typename T>
void SaveFields(YAML::Emitter& out, const Fields<T>& fields, const T& x, const Scenario& s,
                bool flow) {
  if (flow) out << YAML::Flow;
  out << YAML::BeginMap;
  for (const Field<T>* f : Ordered(fields, 0, &Field<T>::save_rank)) {
    if (!f->save || (f->saved && !f->saved(x, s))) continue;
    out << YAML::Key << f->key << YAML::Value;
    f->save(out, x, s);
  }
  out << YAML::EndMap;
}

// The sections, each driven by its tables. Parse* read a section's node (a list, or in a patch
// a map by name, where the format has one) into the scenario; Save* write its value.

// grid (scenario_cell.cc).
void ParseGrid(const Context& ctx, const YAML::Node& node, Grid* grid);
void SaveGrid(YAML::Emitter& out, const Scenario& s);
// robots (scenario_robots.cc).
void ParseRobots(const Context& ctx, const YAML::Node& node, Scenario* s);
void SaveRobots(YAML::Emitter& out, const Scenario& s);
// objects (scenario_cell.cc).
void ParseObjects(const Context& ctx, const YAML::Node& node, Scenario* s);
void SaveObjects(YAML::Emitter& out, const Scenario& s);
// cases (scenario_cases.cc).
void ParseCases(const Context& ctx, const YAML::Node& node, ParseState* state);
void SaveCases(YAML::Emitter& out, const Scenario& s);
// agent (scenario_agent.cc).
void ParseAgent(const Context& ctx, const YAML::Node& node, AgentSettings* agent);
void SaveAgent(YAML::Emitter& out, const Scenario& s);
// faults (scenario_settings.cc); DefaultFaults is true when every setting has its default.
void ParseFaults(const Context& ctx, const YAML::Node& node, const Scenario& s,
                 FaultSettings* faults);
void SaveFaults(YAML::Emitter& out, const Scenario& s);
bool DefaultFaults(const FaultSettings& f);

// observer (scenario_settings.cc); DefaultObserver is true when every setting has its default.
void ParseObserver(const Context& ctx, const YAML::Node& node, ObserverSettings* observer);
void SaveObserver(YAML::Emitter& out, const Scenario& s);
bool DefaultObserver(const ObserverSettings& o);

// unmodelled (scenario_settings.cc): read after the grid and the robots it names.
void ParseUnmodelled(const Context& ctx, const YAML::Node& node, const Scenario& s,
                     UnmodelledFacts* unmodelled);
void SaveUnmodelled(YAML::Emitter& out, const Scenario& s);

}  // namespace ecaif::scenarios::internal
