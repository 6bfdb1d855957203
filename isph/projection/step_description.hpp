#pragma once
// The stages of the step as a case configures them, with the methods and citations of each — what
// `isph check` prints and setup.json records (PySPH-style: a scheme can say what it will do).
#include <string>
#include <vector>

#include "coupling/case/case.hpp"

namespace isph {

struct StageDescription {
  std::string stage;      ///< "PPE source"
  std::string reference;  ///< where formulation.md gives it ("formulation §8.2")
  std::vector<std::string> methods;  ///< "HS: higher-order source — Khayyer & Gotoh (2009), …"
};

std::vector<StageDescription> describe_step(const Case &c);

}  // namespace isph
