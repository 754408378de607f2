// The six CSG parts. Dimensions are in model units (about 1-5 across); each part's closed-form
// volume is written next to its construction. All cutting tools overshoot the solid they cut so
// that no two surfaces coincide.
#include <cmath>
#include <numbers>

#include "csg/parts.h"

namespace hexflow::datasets::csg {

namespace {

constexpr double kPi = std::numbers::pi;

/// Area of the fillet cross-section: an r x r square minus the quarter disc of radius r.
double spandrel_area(double r) { return r * r * (1 - kPi / 4); }
/// Distance of the spandrel's centroid from the square's corner, along each side.
double spandrel_centroid(double r) { return r * (5.0 / 6.0 - kPi / 4) / (1 - kPi / 4); }

BoundingBox make_box(const Vec3& lo, const Vec3& hi) {
  BoundingBox b;
  b.extend(lo);
  b.extend(hi);
  return b;
}

// Angle bracket: base plate and upright plate joined by a concave fillet (r = 0.2) along y, a
// triangular gusset in the middle, two bolt holes in each plate.
PartDefinition bracket() {
  const double t = 0.3, len = 3.0, depth = 1.6, height = 2.0, rf = 0.2, hole = 0.15;
  auto base = box({0, 0, 0}, {len, depth, t});
  auto upright = box({0, 0, 0}, {t, depth, height});
  auto fillet = subtract(box({t - 0.05, -0.1, t - 0.05}, {t + rf, depth + 0.1, t + rf}),
                         {cylinder(1, {t + rf, 0, t + rf}, rf, -1, depth + 1)});
  // The fillet block overshoots in y: clip it to the plate depth.
  fillet = intersect({fillet, box({0, 0, 0}, {len, depth, height})});
  // Gusset: the triangle (t,t), (2.0,t), (t,1.7) in xz, 0.3 thick in y; its box reaches into
  // the plates (where it adds nothing).
  const double gy0 = 0.65, gy1 = 0.95, gx = 2.0, gz = 1.7;
  const Vec3 n(gz - t, 0, gx - t);  // outward normal of the hypotenuse through (gx,t) and (t,gz)
  auto gusset = intersect({box({t - 0.1, gy0, t - 0.1}, {gx, gy1, gz}), half_space(n, n.dot(Vec3(gx, 0, t)))});
  auto solid = unite({base, upright, fillet, gusset});
  solid = subtract(solid, {cylinder(2, {2.3, 0.4, 0}, hole, -1, 1), cylinder(2, {2.3, 1.2, 0}, hole, -1, 1),
                           cylinder(0, {0, 0.4, 1.5}, hole, -1, 1), cylinder(0, {0, 1.2, 1.5}, hole, -1, 1)});
  const double volume = len * depth * t + t * depth * (height - t) + spandrel_area(rf) * (depth - (gy1 - gy0)) +
                        0.5 * (gx - t) * (gz - t) * (gy1 - gy0) - 4 * kPi * hole * hole * t;
  return {{"bracket", "angle bracket: two plates, a concave fillet, a gusset rib and four bolt holes", 0.06, 0.06,
           volume, true},
          make_box({0, 0, 0}, {len, depth, height}),
          solid};
}

// Flange: a disc with six bolt holes, a hub on it joined by a torus fillet, a bore through both.
PartDefinition flange() {
  const double rd = 1.5, td = 0.3, rh = 0.6, th = 1.0, rb = 0.3, rbolt = 0.13, pitch = 1.08, rf = 0.1;
  auto disc = cylinder(2, {0, 0, 0}, rd, 0, td);
  auto hub = cylinder(2, {0, 0, 0}, rh, 0, th);
  // Fillet ring in the corner between hub wall and disc top: the annulus rh..rh+rf,
  // td..td+rf minus the torus that rounds it.
  auto fillet = subtract(cylinder(2, {0, 0, 0}, rh + rf, td - 0.05, td + rf),
                         {torus(2, {0, 0, td + rf}, rh + rf, rf)});
  std::vector<SdfPtr> holes{cylinder(2, {0, 0, 0}, rb, -1, th + 1)};
  for (int i = 0; i < 6; ++i) {
    const double a = 2 * kPi * i / 6;
    holes.push_back(cylinder(2, {pitch * std::cos(a), pitch * std::sin(a), 0}, rbolt, -1, td + 1));
  }
  auto solid = subtract(unite({disc, hub, fillet}), std::move(holes));
  const double fillet_volume = 2 * kPi * (rh + spandrel_centroid(rf)) * spandrel_area(rf);
  const double volume = kPi * rd * rd * td + kPi * rh * rh * (th - td) + fillet_volume - kPi * rb * rb * th -
                        6 * kPi * rbolt * rbolt * td;
  return {{"flange", "flange: disc with six bolt holes, hub with a filleted root, through bore", 0.08, 0.08, volume,
           true},
          make_box({-rd, -rd, 0}, {rd, rd, th}),
          solid};
}

// Gear-like disc: 18 radial-flank teeth (annular sectors of 10 degrees), five lightening holes,
// a centre bore.
PartDefinition gear() {
  const double root = 1.2, tip = 1.5, t = 0.4, bore = 0.25, light = 0.22, light_pitch = 0.72;
  const int teeth = 18;
  const double half = kPi / teeth / 2;  // half-angle of a tooth: teeth fill half the pitch
  std::vector<SdfPtr> parts{cylinder(2, {0, 0, 0}, root, 0, t)};
  for (int i = 0; i < teeth; ++i) {
    const double a = 2 * kPi * i / teeth, a0 = a - half, a1 = a + half;
    // Sector between the rays at a0 and a1: n0 . p <= 0 and n1 . p <= 0.
    const Vec3 n0(std::sin(a0), -std::cos(a0), 0), n1(-std::sin(a1), std::cos(a1), 0);
    parts.push_back(intersect({cylinder(2, {0, 0, 0}, tip, 0, t), half_space(n0, 0), half_space(n1, 0),
                               half_space({-std::cos(a), -std::sin(a), 0}, -(root - 0.1))}));
  }
  std::vector<SdfPtr> holes{cylinder(2, {0, 0, 0}, bore, -1, t + 1)};
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * kPi * (i + 0.5) / 5;
    holes.push_back(cylinder(2, {light_pitch * std::cos(a), light_pitch * std::sin(a), 0}, light, -1, t + 1));
  }
  auto solid = subtract(unite(std::move(parts)), std::move(holes));
  const double volume = kPi * root * root * t + teeth * half * (tip * tip - root * root) * t -
                        kPi * bore * bore * t - 5 * kPi * light * light * t;
  return {{"gear", "gear-like disc: 18 teeth, five lightening holes, centre bore", 0.05, 0.05, volume, true},
          make_box({-tip, -tip, 0}, {tip, tip, t}),
          solid};
}

// Pipe elbow: a quarter torus (bend radius 1.5) with a straight leg and a flange with four
// bolt holes at each end; wall 0.1.
PartDefinition elbow() {
  const double bend = 1.5, ro = 0.4, ri = 0.3, leg = 0.6, rfl = 0.85, tfl = 0.15, rbolt = 0.09, pitch = 0.63;
  const double end = leg + tfl;  // legs and flanges reach from the bend to -end
  auto quadrant = [&](double r) {
    return intersect({torus(2, {0, 0, 0}, bend, r), half_space({-1, 0, 0}, 0), half_space({0, -1, 0}, 0)});
  };
  // Leg A runs along y at x = bend (y from -end to 0), leg B along x at y = bend.
  auto outer = unite({quadrant(ro), cylinder(1, {bend, 0, 0}, ro, -leg, 0), cylinder(0, {0, bend, 0}, ro, -leg, 0),
                      cylinder(1, {bend, 0, 0}, rfl, -end, -leg), cylinder(0, {0, bend, 0}, rfl, -end, -leg)});
  std::vector<SdfPtr> cut{quadrant(ri), cylinder(1, {bend, 0, 0}, ri, -end - 1, 0.01),
                          cylinder(0, {0, bend, 0}, ri, -end - 1, 0.01)};
  for (int i = 0; i < 4; ++i) {
    const double a = 2 * kPi * (i + 0.5) / 4, u = pitch * std::cos(a), v = pitch * std::sin(a);
    cut.push_back(cylinder(1, {bend + u, 0, v}, rbolt, -end - 1, -leg + 0.1));
    cut.push_back(cylinder(0, {0, bend + u, v}, rbolt, -end - 1, -leg + 0.1));
  }
  auto solid = subtract(outer, std::move(cut));
  const double volume = kPi * kPi * bend * (ro * ro - ri * ri) / 2 + 2 * kPi * (ro * ro - ri * ri) * leg +
                        2 * kPi * (rfl * rfl - ri * ri) * tfl - 8 * kPi * rbolt * rbolt * tfl;
  return {{"elbow", "pipe elbow: quarter-torus bend, straight legs, end flanges with bolt holes, wall 0.1", 0.04,
           0.04, volume, true},
          make_box({-end, -end, -rfl}, {bend + rfl, bend + rfl, rfl}),
          solid};
}

// Thin-walled tray: a rounded-rectangle box with walls and floor 0.08 thick (the pocket is the
// outer prism offset inwards), open at the top, three ribs across.
PartDefinition thin_wall() {
  const double lx = 1.6, ly = 1.0, lz = 0.6, w = 0.08, r = 0.15, rib_top = 0.45;
  auto outer = rounded_rect_prism({0, 0, 0}, {lx, ly, lz}, r);
  auto pocket = rounded_rect_prism({w, w, w}, {lx - w, ly - w, lz + 1}, r - w);
  std::vector<SdfPtr> parts{subtract(outer, {pocket})};
  const double rib_x[] = {0.4, 0.8, 1.2};
  for (double x : rib_x) parts.push_back(box({x - w / 2, w / 2, w / 2}, {x + w / 2, ly - w / 2, rib_top}));
  auto area = [](double a, double b, double rr) { return a * b - (4 - kPi) * rr * rr; };
  const double volume = area(lx, ly, r) * lz - area(lx - 2 * w, ly - 2 * w, r - w) * (lz - w) +
                        3 * w * (ly - 2 * w) * (rib_top - w);
  return {{"thin_wall", "thin-walled tray: rounded walls and floor 0.08 thick, three ribs, open top", 0.032, 0.032,
           volume, true},
          make_box({0, 0, 0}, {lx, ly, lz}),
          unite(std::move(parts))};
}

// Engine block: a block with rounded edges (r = 0.12), four cylinder bores from the deck into
// the crank tunnel, an open-bottomed crankcase, ten head-bolt holes and two coolant channels.
// Walls are at least 0.35 thick; the bolt holes and channels (0.24 across) are the detail
// level, left out above voxel 0.1 so that the block also meshes coarsely (20 k tets).
PartDefinition engine_block() {
  const double lx = 5.2, ly = 2.4, lz = 2.6, pitch = 1.2, bore = 0.4, yc = ly / 2;
  const double crank_z = 0.85, crank_r = 0.5, detail_r = 0.12;
  std::vector<SdfPtr> cut;
  for (int i = 0; i < 4; ++i) cut.push_back(cylinder(2, {0.8 + pitch * i, yc, 0}, bore, 1.1, lz + 1));
  cut.push_back(cylinder(0, {0, yc, crank_z}, crank_r, -1, lx + 1));  // crank tunnel through the end walls
  cut.push_back(box({0.4, yc - crank_r, -1}, {lx - 0.4, yc + crank_r, crank_z}));  // crankcase, open below
  auto block = box({0, 0, 0}, {lx, ly, lz}, 0.12);
  auto coarse = subtract(block, cut);
  const double bolt_x[] = {0.4, 1.4, 2.6, 3.8, 4.8};
  for (double y : {0.4, ly - 0.4}) {
    for (double x : bolt_x) cut.push_back(cylinder(2, {x, y, 0}, detail_r, 1.9, lz + 1));
    cut.push_back(cylinder(0, {0, y, 1.5}, detail_r, -1, lx + 1));  // coolant channel
  }
  auto solid = subtract(block, std::move(cut));
  // No closed form (the bores cut the tunnel, the holes meet the rounded deck edge): the values
  // are integrate_csg_volume("engine_block", 0.005, voxel) at both levels of detail, checked by
  // the tests at a coarser cell.
  PartDefinition part{{"engine_block",
                       "engine block: four bores into a crank tunnel, open crankcase, ten bolt holes, two coolant "
                       "channels; scales from 20 k to 10 M+ tets",
                       0.08, 0.18, 0, false},
                      make_box({0, 0, 0}, {lx, ly, lz}),
                      solid};
  part.info.volume = 22.8386;
  part.info.coarse_volume = 23.6264;
  part.info.detail_voxel = 0.1;
  // TetGen makes 15-35 tets per surface triangle at coarse sizes: at adaptivity 0.6 the surface
  // (1.5 k triangles) alone needs ~24 k tets, at 0.8 it has 1.16 k and the floor is 16 k, with
  // the same genus (every bore and the tunnel kept). At 1.0 the walls sag (-9% volume).
  part.info.max_adaptivity = 0.8;
  part.coarse_sdf = coarse;
  return part;
}

}  // namespace

const std::vector<PartDefinition>& part_definitions() {
  static const std::vector<PartDefinition> parts = {bracket(), flange(), gear(), elbow(), thin_wall(), engine_block()};
  return parts;
}

const PartDefinition* find_part(std::string_view name) {
  for (const auto& p : part_definitions())
    if (p.info.name == name) return &p;
  return nullptr;
}

}  // namespace hexflow::datasets::csg
