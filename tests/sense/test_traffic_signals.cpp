// Stop bars of traffic lights on town03's signalised junctions.
#include <catch2/catch.hpp>
#include <map>

#include "egads/common/error.h"
#include "egads/sense/traffic_signals.h"
#include "egads/sim/net_file.h"

namespace {

std::string Town03() { return std::string(EGADS_SOURCE_DIR) + "/networks/town03/town03.net.xml"; }

}  // namespace

TEST_CASE("traffic signals: SUMO's signal characters map to red, yellow and go", "[sense][signals]") {
  using egads::SignalColor;
  CHECK(egads::SignalColorOf('r') == SignalColor::kRed);
  CHECK(egads::SignalColorOf('u') == SignalColor::kRed);
  CHECK(egads::SignalColorOf('y') == SignalColor::kYellow);
  for (char go : std::string("GgsoO")) CHECK(egads::SignalColorOf(go) == SignalColor::kGreen);
  CHECK_THROWS_AS(egads::SignalColorOf('x'), egads::SimError);
}

TEST_CASE("traffic signals: a lane's colour is its route link's, else its most permissive link's", "[sense][signals]") {
  const egads::NetFile net = egads::ReadNetFile(Town03());
  const egads::TrafficSignals signals(net);
  REQUIRE(signals.lane_count() > 12);
  // A signalised lane with two links of one light that lead to different lanes.
  std::map<std::string, std::vector<const egads::NetConnection*>> by_lane;
  for (const auto& c : net.connections)
    if (!c.tl.empty()) by_lane[c.from_edge + "_" + std::to_string(c.from_lane)].push_back(&c);
  const egads::NetConnection *take = nullptr, *other = nullptr;
  std::string lane_id;
  for (const auto& [id, links] : by_lane)
    if (links.size() >= 2 && links[0]->tl == links[1]->tl && links[0]->to_edge != links[1]->to_edge) {
      take = links[0], other = links[1], lane_id = id;
      break;
    }
  REQUIRE(take != nullptr);
  const auto lane = net.lane_index.find(lane_id);
  REQUIRE(lane != net.lane_index.end());
  const Eigen::Vector2d end = net.lanes[static_cast<size_t>(lane->second)].shape_m.back();

  std::map<std::string, int> asked;
  std::string state(64, 'G');
  state[static_cast<size_t>(take->link_index)] = 'r';
  auto state_of = [&](const std::string& tls) {
    ++asked[tls];
    return state;
  };
  std::vector<egads::SignalMark> marks;
  const std::unordered_set<std::string> route = {take->to_edge + "_" + std::to_string(take->to_lane)};
  signals.Marks(end, 0.5, route, state_of, &marks);
  REQUIRE(marks.size() == 1);
  CHECK(marks[0].color == egads::SignalColor::kRed);
  CHECK((marks[0].stop_m - end).norm() < 1e-9);
  CHECK(asked[take->tl] == 1);
  // Off the route, the other link is green: traffic may come out of the lane.
  signals.Marks(end, 0.5, {}, state_of, &marks);
  CHECK(marks.empty());
  state[static_cast<size_t>(other->link_index)] = 'y';
  for (char& s : state) s = s == 'G' ? 'r' : s;
  signals.Marks(end, 0.5, {}, state_of, &marks);
  REQUIRE(marks.size() == 1);
  CHECK(marks[0].color == egads::SignalColor::kYellow);

  // Every signalised lane, all red: one mark each; all green: none.
  state.assign(64, 'r');
  signals.Marks(end, 1e6, {}, state_of, &marks);
  CHECK(static_cast<int>(marks.size()) == signals.lane_count());
  state.assign(64, 'G');
  signals.Marks(end, 1e6, {}, state_of, &marks);
  CHECK(marks.empty());
  // A state shorter than the network's link indices names the light.
  state.clear();
  CHECK_THROWS_WITH(signals.Marks(end, 1e6, {}, state_of, &marks), Catch::Contains("traffic light"));
}
