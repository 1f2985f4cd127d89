// An agent process for ecaif in C++: each timestep it moves a robot to a point drawn at random.
//
//   cmake --build build --target ecaif_example_random_agent
//   build/bin/ecaif run scenarios/data/paper.yaml --agent
//   random=exec:build/bin/ecaif_example_random_agent
//
// It speaks the protocol ecaif-agent/1 (docs/agent-protocol.md): one JSON object per line on
// stdin and stdout (nlohmann-json reads and writes them). It is the floor of the benchmark, a
// chance agent, and the cheapest possible decision, which makes it the probe of what the
// protocol itself costs per decision (bench/perf/agents_benchmark.cc).
//
// Its draws are seeded by the episode's seed, so one seed gives one episode.

#include <cstdint>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

int main() {
  std::ios::sync_with_stdio(false);
  std::vector<std::string> moves;  // every Move of the episode's action list
  std::mt19937_64 rng;
  std::string line;
  while (std::getline(std::cin, line)) {
    const nlohmann::json message = nlohmann::json::parse(line);
    const std::string type = message.at("type");
    if (type == "episode") {
      // the action names, e.g. "Move(UR5e,P7)" and "Stop(COBOTTA)"; keep the moves
      moves.clear();
      for (const nlohmann::json& action : message.at("actions")) {
        const std::string name = action;
        if (name.rfind("Move(", 0) == 0) moves.push_back(name);
      }
      rng.seed(message.at("seed").get<std::uint64_t>());
      std::cout << R"({"type": "ready"})" << std::endl;  // std::endl flushes: the harness waits
    } else if (type == "step") {
      // the observation is message["observation"]; this agent does not look at it
      nlohmann::json answer = {{"action", nullptr}};
      if (!moves.empty()) {
        std::uniform_int_distribution<std::size_t> pick(0, moves.size() - 1);
        answer["action"] = moves[pick(rng)];
        answer["probability"] = 1.0 / static_cast<double>(moves.size());
      }
      std::cout << answer.dump() << std::endl;
    }
    // "end" (success, timesteps, cause) needs no answer
  }
  return 0;
}
