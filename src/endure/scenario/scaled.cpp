// The paper scenario scaled up for speed and scale studies (`endure bench`): the paper's
// 3.2 x 2 m arena with its sites is one tile; N robots get ceil(N / 5) tiles laid out in a grid
// as square as possible, so robot density, sites per robot and the distances inside a tile are
// the paper's at every N. Robots are dealt to the tiles (robots.placement_tiles_x/y), each tile's
// drawn inside it as the paper's are in its arena.
#include <cmath>

#include "endure/scenario/scenario_def.hpp"

namespace endure {

ScenarioDef scaled_paper_scenario_def(std::int64_t robots) {
  const ScenarioDef tile = paper_scenario_def();
  const double tile_w_m = tile.arena.x_max_m - tile.arena.x_min_m;
  const double tile_h_m = tile.arena.y_max_m - tile.arena.y_min_m;
  const std::int64_t tiles = (robots + tile.robots.count - 1) / tile.robots.count;
  const auto cols = static_cast<std::int64_t>(std::ceil(std::sqrt(static_cast<double>(tiles))));
  const std::int64_t rows = (tiles + cols - 1) / cols;

  ScenarioDef def = tile;
  def.name = "paper-x" + std::to_string(robots);
  def.robots.count = robots;
  // Each tile's robots start in it, so robot indices follow the tiles as the sites' do.
  def.robots.placement_tiles_x = cols;
  def.robots.placement_tiles_y = rows;
  def.arena = {tile.arena.x_min_m, tile.arena.x_min_m + static_cast<double>(cols) * tile_w_m,
               tile.arena.y_min_m, tile.arena.y_min_m + static_cast<double>(rows) * tile_h_m};
  def.sites.treasures.clear();
  def.sites.bins.clear();
  def.sites.stations.clear();
  for (std::int64_t t = 0; t < tiles; ++t) {
    const Vec2 shift{static_cast<double>(t % cols) * tile_w_m,
                     static_cast<double>(t / cols) * tile_h_m};
    for (TreasureDef site : tile.sites.treasures) {
      site.position_m = site.position_m + shift;
      def.sites.treasures.push_back(site);
    }
    for (BinDef bin : tile.sites.bins) def.sites.bins.push_back({bin.position_m + shift});
    for (StationDef s : tile.sites.stations) def.sites.stations.push_back({s.position_m + shift});
  }
  return def;
}

}  // namespace endure
