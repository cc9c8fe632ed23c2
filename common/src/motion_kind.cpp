#include "dlc/motion_kind.hpp"

#include <cstddef>

#include "dlc_types/constants.hpp"

namespace dlc {
namespace {

// The base planes (jump_plane.hpp). Rows in enum order.
constexpr std::array<PlaneKindInfo, 3> kPlaneKinds{{
    {/*kind=*/PlaneKind::sagittal, /*name=*/"sagittal", /*plan_file_name=*/"sagittal",
     /*base_heading=*/0.0, /*vertical_axis=*/false, /*u_field=*/"x",
     // a = +y: θ is the pitch, positive nose-down.
     /*theta_field=*/{"pitch", &Target::pitch}, /*theta_sign=*/1.0,
     /*cspace_prefix=*/"", /*cspace_box=*/{{{-0.45, 0.45}, {0.0, 0.6}, {-2.0, 1.0}}}},
    {/*kind=*/PlaneKind::coronal, /*name=*/"coronal", /*plan_file_name=*/"coronal",
     /*base_heading=*/types::kPi / 2, /*vertical_axis=*/false, /*u_field=*/"y",
     // e_u = +y makes a = −x, so θ = −roll.
     /*theta_field=*/{"roll", &Target::roll}, /*theta_sign=*/-1.0,
     // The feet are closer across the body, so the roll workspace is narrower.
     /*cspace_prefix=*/"coronal_", /*cspace_box=*/{{{-0.35, 0.35}, {0.0, 0.6}, {-2.0, 2.0}}}},
    // The sagittal plane with the body turning about the vertical: the plan file calls it "3d".
    {/*kind=*/PlaneKind::yaw, /*name=*/"yaw", /*plan_file_name=*/"3d",
     /*base_heading=*/0.0, /*vertical_axis=*/true, /*u_field=*/"x",
     /*theta_field=*/{"yaw", &Target::yaw}, /*theta_sign=*/1.0,
     // θ is the body's turn over the standing feet.
     /*cspace_prefix=*/"yaw_", /*cspace_box=*/{{{-0.45, 0.45}, {0.0, 0.6}, {-1.0, 1.0}}}},
}};

// The contact schedules, in plane terms (motion.hpp). Rows in enum order.
constexpr std::array<ScheduleInfo, 3> kSchedules{{
    // The rear pair pushes last: the front jump, the flips.
    {/*kind=*/Schedule::four_then_rear, /*name=*/"four_then_rear",
     /*push_mode=*/ContactMode::rear_pair},
    // The front pair pushes last: the rear jump.
    {/*kind=*/Schedule::four_then_front, /*name=*/"four_then_front",
     /*push_mode=*/ContactMode::front_pair},
    // Both pairs push to the end: the body leaves level.
    {/*kind=*/Schedule::four_then_four, /*name=*/"four_then_four",
     /*push_mode=*/ContactMode::four_feet},
}};

template <class Info, std::size_t N>
constexpr bool in_enum_order(const std::array<Info, N>& table) {
  for (std::size_t i = 0; i < N; ++i)
    if (static_cast<std::size_t>(table[i].kind) != i) return false;
  return true;
}
static_assert(in_enum_order(kPlaneKinds), "kPlaneKinds rows must be in PlaneKind order");
static_assert(in_enum_order(kSchedules), "kSchedules rows must be in Schedule order");

template <class Info, std::size_t N>
auto kinds_of(const std::array<Info, N>& table) {
  std::vector<decltype(Info::kind)> kinds;
  kinds.reserve(N);
  for (const Info& info : table) kinds.push_back(info.kind);
  return kinds;
}

template <class Info, std::size_t N>
auto kind_named(const std::array<Info, N>& table, const std::string& name)
    -> std::optional<decltype(Info::kind)> {
  for (const Info& info : table)
    if (name == info.name) return info.kind;
  return std::nullopt;
}

template <class Info, std::size_t N>
std::string names_of(const std::array<Info, N>& table) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) out += i + 1 == N ? " or " : ", ";
    out += table[i].name;
  }
  return out;
}

}  // namespace

const PlaneKindInfo& plane_kind_info(PlaneKind kind) {
  return kPlaneKinds.at(static_cast<std::size_t>(kind));
}

const ScheduleInfo& schedule_info(Schedule schedule) {
  return kSchedules.at(static_cast<std::size_t>(schedule));
}

const std::vector<PlaneKind>& plane_kinds() {
  static const std::vector<PlaneKind> kinds = kinds_of(kPlaneKinds);
  return kinds;
}

const std::vector<Schedule>& schedules() {
  static const std::vector<Schedule> kinds = kinds_of(kSchedules);
  return kinds;
}

std::optional<PlaneKind> plane_kind_named(const std::string& name) {
  return kind_named(kPlaneKinds, name);
}

std::optional<Schedule> schedule_named(const std::string& name) {
  return kind_named(kSchedules, name);
}

std::string plane_kind_names() {
  return names_of(kPlaneKinds);
}

std::string schedule_names() {
  return names_of(kSchedules);
}

const char* to_string(PlaneKind kind) {
  return plane_kind_info(kind).name;
}

const char* to_string(Schedule schedule) {
  return schedule_info(schedule).name;
}

}  // namespace dlc
