#pragma once
// The scene the pipeline tests run: 300 equal spheres, packed in a few milliseconds, and a draft flow.
namespace porepack::testing {
inline constexpr const char* kSmallScene = R"(
[domain]
size = [2e-3, 2e-3]
[sizes]
distribution = "uniform"
median_radius = 2.5e-4
[packing]
count = 300
seed = 1
[flow]
accuracy = "draft"
)";
}  // namespace porepack::testing
