#include "hns/sim/world.hpp"

#include <box2d/box2d.h>

#include <cmath>
#include <cstring>

namespace hns {

namespace {

// Collision categories: hiders pass through hiders and seekers (a seeker touching
// a hider is a capture, decided by distance, not a bounce).
constexpr uint16_t kWallBit = 0x1, kObstacleBit = 0x2, kSeekerBit = 0x4, kHiderBit = 0x8;

b2Vec2 to_b2(const Vec2& v) { return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())); }

void add_box(b2Body* body, const Vec2& centre_local, const Vec2& half, double angle, uint16_t category) {
  b2PolygonShape shape;
  shape.SetAsBox(static_cast<float>(half.x()), static_cast<float>(half.y()), to_b2(centre_local),
                 static_cast<float>(angle));
  b2FixtureDef fixture;
  fixture.shape = &shape;
  fixture.filter.categoryBits = category;
  fixture.filter.maskBits = kSeekerBit | kHiderBit;
  body->CreateFixture(&fixture);
}

// Turns `from` toward `to` by at most max_turn (rad); max_turn <= 0 turns at once.
double turn_toward(double from, double to, double max_turn) {
  const double delta = wrap_angle(to - from);
  if (max_turn <= 0 || std::abs(delta) <= max_turn) return wrap_angle(to);
  return wrap_angle(from + (delta > 0 ? max_turn : -max_turn));
}

std::vector<Agent> agents_at(const std::vector<Pose>& poses) {
  std::vector<Agent> agents;
  for (const Pose& p : poses) agents.push_back({p, true, -1.0});
  return agents;
}

}  // namespace

World::World(const SimConfig& cfg, Setting setting, uint64_t episode_seed) : cfg_(cfg), seed_(episode_seed) {
  Rng map_rng(derive_seed(episode_seed, 1));
  map_ = generate_map(cfg, map_rng);
  Rng spawn_rng(derive_seed(episode_seed, 2));
  const auto spawns = generate_spawns(cfg, map_.scene, setting.seekers + setting.hiders, spawn_rng);
  seekers_ = agents_at({spawns.begin(), spawns.begin() + setting.seekers});
  hiders_ = agents_at({spawns.begin() + setting.seekers, spawns.end()});
  build_bodies();
  start_noise();
}

World::World(const SimConfig& cfg, MapLayout map, const std::vector<Pose>& seekers, const std::vector<Pose>& hiders)
    : cfg_(cfg), map_(std::move(map)), seekers_(agents_at(seekers)), hiders_(agents_at(hiders)) {
  build_bodies();
  start_noise();
}

// The noise streams of this episode, and the first measurement.
void World::start_noise() {
  const int agents = static_cast<int>(seekers_.size() + hiders_.size());
  pose_noise_ = cfg_.noise.any_pose();
  actuation_noise_ = cfg_.noise.any_actuation();
  if (pose_noise_) sensor_ = PoseSensor(cfg_.noise, seed_);
  if (actuation_noise_) actuation_ = Actuation(cfg_.noise, seed_, agents);
  seen_seekers_ = seekers_;
  seen_hiders_ = hiders_;
  measure();
}

// One motion-capture frame: the seen agents are the true ones with measured poses.
// pose_agents limits the noise to one team (the sweep's diagnosis); every agent
// still draws, so the other team's jitter is the same either way. In place: this
// runs every physics step.
void World::measure() {
  if (!pose_noise_) return;
  const PoseAgents who = cfg_.noise.pose_agents;
  auto frame = [&](const std::vector<Agent>& truth, std::vector<Agent>& seen, int first, bool noisy) {
    for (size_t i = 0; i < truth.size(); ++i) {
      const Pose measured = sensor_.measure(first + static_cast<int>(i), truth[i].pose);
      seen[i] = truth[i];
      if (noisy) seen[i].pose = measured;
    }
  };
  frame(seekers_, seen_seekers_, 0, who != PoseAgents::Hiders);
  frame(hiders_, seen_hiders_, static_cast<int>(seekers_.size()), who != PoseAgents::Seekers);
}

World::~World() = default;

std::unique_ptr<World> World::clone() const {
  std::unique_ptr<World> copy(new World());
  copy->cfg_ = cfg_;
  copy->map_ = map_;
  copy->seed_ = seed_;
  copy->seekers_ = seekers_;
  copy->hiders_ = hiders_;
  copy->build_bodies();
  copy->steps_ = steps_;
  copy->seeker_contacts_ = seeker_contacts_;
  copy->hider_contacts_ = hider_contacts_;
  copy->pose_noise_ = pose_noise_;
  copy->actuation_noise_ = actuation_noise_;
  copy->sensor_ = sensor_;
  copy->seen_seekers_ = seen_seekers_;
  copy->seen_hiders_ = seen_hiders_;
  copy->actuation_ = actuation_;
  // The lag filters on the bodies' velocities: they carry over too.
  for (size_t i = 0; i < seeker_bodies_.size(); ++i)
    copy->seeker_bodies_[i]->SetLinearVelocity(seeker_bodies_[i]->GetLinearVelocity());
  for (size_t i = 0; i < hider_bodies_.size(); ++i)
    copy->hider_bodies_[i]->SetLinearVelocity(hider_bodies_[i]->GetLinearVelocity());
  // Caught hiders leave the physics, as capture() does.
  for (size_t h = 0; h < hiders_.size(); ++h)
    if (!hiders_[h].alive) copy->hider_bodies_[h]->SetEnabled(false);
  return copy;
}

std::unique_ptr<World> World::clone_known(uint64_t noise_seed, const std::vector<std::optional<Vec2>>& known) const {
  std::unique_ptr<World> copy = clone(noise_seed);
  for (size_t h = 0; h < copy->hiders_.size(); ++h) {
    Agent& a = copy->hiders_[h];
    if (!a.alive) continue;
    b2Body* body = copy->hider_bodies_[h];
    if (h < known.size() && known[h]) {
      if ((*known[h] - a.pose.position).norm() > 1e-9) {
        a.pose.position = *known[h];
        body->SetTransform(to_b2(a.pose.position), body->GetAngle());
        body->SetLinearVelocity(b2Vec2(0, 0));
      }
    } else {
      a.alive = false;  // unknown: not in the game the clone plays
      body->SetEnabled(false);
    }
    if (copy->pose_noise_) copy->seen_hiders_[h] = a;
  }
  return copy;
}

std::unique_ptr<World> World::clone(uint64_t noise_seed) const {
  std::unique_ptr<World> copy = clone();
  if (pose_noise_) copy->sensor_.reseed(derive_seed(noise_seed, kPoseNoiseStream));
  if (actuation_noise_) copy->actuation_.reseed(derive_seed(noise_seed, kActuationStream));
  return copy;
}

void World::build_bodies() {
  dt_ = 1.0 / cfg_.time.physics_hz;
  max_steps_ = static_cast<int>(std::llround(cfg_.time.episode_seconds * cfg_.time.physics_hz));
  seeker_contacts_.assign(seekers_.size(), {});
  hider_contacts_.assign(hiders_.size(), {});
  physics_ = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));

  // Boundary walls: four static boxes centred at +-(half + thickness/2).
  b2BodyDef static_def;
  b2Body* walls = physics_->CreateBody(&static_def);
  const double h = cfg_.arena.half_size, t = cfg_.arena.wall_thickness, c = h + t / 2, len = h + t;
  add_box(walls, {c, 0}, {t / 2, len}, 0, kWallBit);
  add_box(walls, {-c, 0}, {t / 2, len}, 0, kWallBit);
  add_box(walls, {0, c}, {len, t / 2}, 0, kWallBit);
  add_box(walls, {0, -c}, {len, t / 2}, 0, kWallBit);

  // Obstacles: their boxes and circles as static fixtures.
  b2Body* obstacles = physics_->CreateBody(&static_def);
  for (const Shape& s : map_.scene.shapes) {
    if (s.kind == Shape::Kind::Box) {
      add_box(obstacles, s.centre, s.half, s.angle, kObstacleBit);
      continue;
    }
    b2CircleShape circle;
    circle.m_p = to_b2(s.centre);
    circle.m_radius = static_cast<float>(s.radius);
    b2FixtureDef fixture;
    fixture.shape = &circle;
    fixture.filter.categoryBits = kObstacleBit;
    fixture.filter.maskBits = kSeekerBit | kHiderBit;
    obstacles->CreateFixture(&fixture);
  }

  // Agents: dynamic discs whose velocity we set every step.
  auto make_agent = [&](const Agent& a, uint16_t category, uint16_t mask) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position = to_b2(a.pose.position);
    def.fixedRotation = true;
    b2Body* body = physics_->CreateBody(&def);
    b2CircleShape disc;
    disc.m_radius = static_cast<float>(cfg_.agents.radius);
    b2FixtureDef fixture;
    fixture.shape = &disc;
    fixture.density = 1.0f;
    fixture.friction = 0.0f;
    fixture.filter.categoryBits = category;
    fixture.filter.maskBits = mask;
    body->CreateFixture(&fixture);
    return body;
  };
  for (const Agent& a : seekers_) seeker_bodies_.push_back(make_agent(a, kSeekerBit, kWallBit | kObstacleBit | kSeekerBit));
  for (const Agent& a : hiders_) hider_bodies_.push_back(make_agent(a, kHiderBit, kWallBit | kObstacleBit));
}

// The physics step as named phases.
void World::step(const std::vector<double>& seeker_headings, const std::vector<double>& hider_headings) {
  if (done()) return;
  move(seeker_headings, hider_headings);
  collide();
  capture();
  sense_contacts();
  ++steps_;
  measure();
}

// Move: turn each agent toward its desired heading at its turn rate; constant speed along it.
// With actuation noise, the velocity is Actuation's: this decision step's errors,
// through the lag from the body's velocity now.
void World::move(const std::vector<double>& seeker_headings, const std::vector<double>& hider_headings) {
  const auto& ac = cfg_.agents;
  const bool noisy = actuation_noise_;
  if (noisy && steps_ % cfg_.time.decision_every == 0) actuation_.new_command();
  auto drive = [&](std::vector<Agent>& agents, std::vector<b2Body*>& bodies, const std::vector<double>& headings,
                   double turn_rate_deg, double speed, int first) {
    for (size_t i = 0; i < agents.size(); ++i) {
      if (!agents[i].alive) continue;
      agents[i].pose.yaw = turn_toward(agents[i].pose.yaw, headings[i], deg2rad(turn_rate_deg) * dt_);
      if (!noisy) {
        bodies[i]->SetLinearVelocity(to_b2(unit(agents[i].pose.yaw) * speed));
        continue;
      }
      const b2Vec2 now = bodies[i]->GetLinearVelocity();
      const Vec2 v = actuation_.velocity(first + static_cast<int>(i), agents[i].pose.yaw, speed, Vec2(now.x, now.y), dt_);
      bodies[i]->SetLinearVelocity(to_b2(v));
    }
  };
  drive(seekers_, seeker_bodies_, seeker_headings, ac.seeker_turn_rate, ac.seeker_speed, 0);
  drive(hiders_, hider_bodies_, hider_headings, ac.hider_turn_rate, ac.hider_speed, static_cast<int>(seekers_.size()));
}

// Collide: Box2D resolves contacts with walls, obstacles and between seekers.
void World::collide() {
  physics_->Step(static_cast<float>(dt_), 8, 3);
  auto read_back = [](std::vector<Agent>& agents, std::vector<b2Body*>& bodies) {
    for (size_t i = 0; i < agents.size(); ++i) {
      const b2Vec2 p = bodies[i]->GetPosition();
      agents[i].pose.position = Vec2(p.x, p.y);
    }
  };
  read_back(seekers_, seeker_bodies_);
  read_back(hiders_, hider_bodies_);
}

// Capture: a seeker touching a hider (centre distance <= capture_distance) removes it.
void World::capture() {
  const double reach2 = cfg_.agents.capture_distance * cfg_.agents.capture_distance;
  for (size_t h = 0; h < hiders_.size(); ++h) {
    if (!hiders_[h].alive) continue;
    for (const Agent& s : seekers_) {
      if ((s.pose.position - hiders_[h].pose.position).squaredNorm() > reach2) continue;
      hiders_[h].alive = false;
      hiders_[h].caught_at = (steps_ + 1) * dt_;
      hider_bodies_[h]->SetEnabled(false);
      break;
    }
  }
}

// Contacts the heuristics react to: boundary walls and other seekers.
void World::sense_contacts() {
  const double touch = cfg_.agents.radius + 0.05;
  auto wall_contact = [&](const Agent& a, Contacts& c) {
    c = {};
    const Vec2& p = a.pose.position;
    const double h = map_.scene.half_size;
    if (p.x() > h - touch) c.wall_normal.x() -= 1;
    if (p.x() < -h + touch) c.wall_normal.x() += 1;
    if (p.y() > h - touch) c.wall_normal.y() -= 1;
    if (p.y() < -h + touch) c.wall_normal.y() += 1;
    c.wall = c.wall_normal.squaredNorm() > 0;
    if (c.wall) c.wall_normal.normalize();
  };
  for (size_t i = 0; i < hiders_.size(); ++i) wall_contact(hiders_[i], hider_contacts_[i]);
  const double bump2 = (2 * cfg_.agents.radius + 0.05) * (2 * cfg_.agents.radius + 0.05);
  for (size_t i = 0; i < seekers_.size(); ++i) {
    wall_contact(seekers_[i], seeker_contacts_[i]);
    for (size_t j = 0; j < seekers_.size(); ++j)
      if (j != i && (seekers_[i].pose.position - seekers_[j].pose.position).squaredNorm() <= bump2)
        seeker_contacts_[i].seeker = true;
  }
}

int World::hiders_left() const {
  int n = 0;
  for (const Agent& h : hiders_) n += h.alive ? 1 : 0;
  return n;
}

double World::last_capture_time() const {
  double t = -1.0;
  for (const Agent& h : hiders_) t = std::max(t, h.caught_at);
  return t;
}

uint64_t World::state_hash() const {
  uint64_t hash = 1469598103934665603ull;
  auto feed = [&](const void* data, size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
  };
  for (const auto* team : {&seekers_, &hiders_}) {
    for (const Agent& a : *team) {
      feed(a.pose.position.data(), 2 * sizeof(double));
      feed(&a.pose.yaw, sizeof(double));
      const unsigned char alive = a.alive ? 1 : 0;
      feed(&alive, 1);
    }
  }
  feed(&steps_, sizeof(steps_));
  return hash;
}

}  // namespace hns
