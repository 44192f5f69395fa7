// The --seed option of every command. Seeds are unsigned 64-bit: "-1" must be refused, where
// CLI11 alone would wrap it to 2^64 − 1 and run with that seed without a word.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace cli {

inline CLI::Option* addSeedOption(CLI::App& sub, std::uint64_t& seed, const std::string& help) {
  return sub.add_option("--seed", seed, help)
      ->check(CLI::Validator(
          [](std::string& value) {
            return value.find('-') == std::string::npos
                       ? std::string()
                       : "must be a whole number ≥ 0, got " + value;
          },
          "UINT64"));
}

}  // namespace cli
