// The robot file's "pmd" block: published PMD data in Kautham's convention,
// the 11->13 map, converted and completed into the core's PmdModel.
#pragma once

#include <string>
#include <vector>

#include "handplan/geometry/robot_model.hpp"
#include "json_reader.hpp"

namespace handplan::io {

// The block as read (Kautham's sign convention, full box sides).
struct PublishedPmd {
  std::vector<std::string> coordinates;
  std::vector<bool> kautham_flip;
  std::vector<double> kautham_mean;
  std::vector<int> pca_index;                 // per published column
  std::vector<double> eig_value;              // per published column (full side)
  std::vector<std::vector<double>> columns;   // per published column, H entries
};

PublishedPmd read_published_pmd(JsonObject& pmd, const RobotModel& robot);

// Reads the block into robot.pmd (the map, then the converted and completed model).
void load_pmd(JsonObject& pmd, RobotModel& robot);

}  // namespace handplan::io
