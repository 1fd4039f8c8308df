#include "planar_linkage.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>

namespace equibal {

int PlanarLinkage::designed_links() const {
    return static_cast<int>(std::count_if(links.begin(), links.end(), [](const PlanarLink& l) { return l.designed(); }));
}

double PlanarLinkage::total_mass() const {
    double m = 0.0;
    for (const PlanarLink& l : links) m += l.mass;
    return m;
}

int PlanarLinkage::slide_of_block(int link) const {
    for (std::size_t s = 0; s < slides.size(); ++s)
        if (slides[s].block == link) return static_cast<int>(s);
    return -1;
}

int planar_revolute_pairs(const PlanarLinkage& linkage) {
    // A point named by k bodies (the links through it, and the ground for a ground point) joins them with
    // k - 1 revolute pairs.
    int pairs = 0;
    for (std::size_t p = 0; p < linkage.points.size(); ++p) {
        int bodies = linkage.points[p].ground ? 1 : 0;
        for (const PlanarLink& l : linkage.links)
            if (std::find(l.points.begin(), l.points.end(), static_cast<int>(p)) != l.points.end()) ++bodies;
        if (bodies >= 2) pairs += bodies - 1;
    }
    return pairs;
}

int planar_mobility(const PlanarLinkage& linkage) {
    const int n = static_cast<int>(linkage.links.size());
    return 3 * n - 2 * (planar_revolute_pairs(linkage) + static_cast<int>(linkage.slides.size()));
}

PlanarConstraints::PlanarConstraints(const PlanarLinkage& linkage) : linkage_(linkage) {
    const auto& P = linkage.points;
    coordinate_.assign(P.size(), -1);
    for (std::size_t p = 0; p < P.size(); ++p)
        if (!P[p].ground) {
            coordinate_[p] = static_cast<int>(2 * moving_.size());
            moving_.push_back(static_cast<int>(p));
        }
    scale_ = 0.0;
    for (std::size_t i = 0; i < linkage.links.size(); ++i) {
        const PlanarLink& link = linkage.links[i];
        if (!link.designed()) continue;
        const int o = link.points[0], x = link.points[1];
        const Vector2d d = P[x].position - P[o].position;
        const double l = d.norm();
        scale_ += l;
        using K = PlanarConstraint::Kind;
        if (static_cast<int>(i) == linkage.driver) {
            constraints_.push_back({K::DriverX, x, o, x, l, 0.0, -1});
            constraints_.push_back({K::DriverY, x, o, x, l, 0.0, -1});
            phi0_ = std::atan2(d.y(), d.x());
        } else {
            constraints_.push_back({K::Distance, x, o, x, l, 0.0, -1});
        }
        // A further point at local (x, y): P = P0 + (x / l) d + (y / l) S d.
        for (std::size_t k = 2; k < link.points.size(); ++k) {
            const int p = link.points[k];
            const Vector2d r = P[p].position - P[o].position;
            const double a = d.dot(r) / (l * l), b = cross(d, r) / (l * l);
            constraints_.push_back({K::FixedInLinkX, p, o, x, a, b, -1});
            constraints_.push_back({K::FixedInLinkY, p, o, x, a, b, -1});
        }
    }
    if (phi0_ < 0.0) phi0_ += 2.0 * std::numbers::pi;
    std::vector<Vector2d> pose;
    for (const PlanarPoint& p : P) pose.push_back(p.position);
    for (std::size_t s = 0; s < linkage.slides.size(); ++s) {
        const PlanarLink& block = linkage.links[static_cast<std::size_t>(linkage.slides[s].block)];
        using K = PlanarConstraint::Kind;
        constraints_.push_back({K::OnLine, block.points[0], -1, -1, 0.0, 0.0, static_cast<int>(s)});
        if (block.designed()) {
            // The block's axis at its drawn angle theta0 to the line: sin(theta - theta0) = 0.
            const Vector2d u = line_direction(static_cast<int>(s), pose);
            const Vector2d f = (pose[block.points[1]] - pose[block.points[0]]).normalized();
            constraints_.push_back({K::KeepsDirection, block.points[1], block.points[0], block.points[1], u.dot(f),
                                    cross(u, f), static_cast<int>(s)});
        }
    }
    if (!(scale_ > 0.0)) scale_ = 1.0;
}

void PlanarConstraints::positions(const Eigen::VectorXd& q, std::vector<Vector2d>& out) const {
    out.resize(linkage_.points.size());
    for (std::size_t p = 0; p < out.size(); ++p)
        out[p] = coordinate_[p] < 0 ? linkage_.points[p].position : Vector2d(q.segment<2>(coordinate_[p]));
}

Eigen::VectorXd PlanarConstraints::coordinates_at(std::span<const Vector2d> positions) const {
    Eigen::VectorXd q(coordinates());
    for (int p : moving_) q.segment<2>(coordinate_[static_cast<std::size_t>(p)]) = positions[static_cast<std::size_t>(p)];
    return q;
}

Vector2d PlanarConstraints::line_vector(int slide, std::span<const Vector2d> p) const {
    const PlanarSlide& s = linkage_.slides[static_cast<std::size_t>(slide)];
    if (s.along == kGroundBody) return s.line_direction;
    return p[static_cast<std::size_t>(s.line[1])] - p[static_cast<std::size_t>(s.line[0])];
}

Vector2d PlanarConstraints::line_point(int slide, std::span<const Vector2d> p) const {
    const PlanarSlide& s = linkage_.slides[static_cast<std::size_t>(slide)];
    return s.along == kGroundBody ? s.line_point : p[static_cast<std::size_t>(s.line[0])];
}

Vector2d PlanarConstraints::line_direction(int slide, std::span<const Vector2d> p) const {
    return line_vector(slide, p).normalized();
}

void PlanarConstraints::evaluate(std::span<const Vector2d> p, double phi, Eigen::VectorXd& Phi,
                                 Eigen::MatrixXd& J) const {
    Phi.resize(equations());
    J.setZero(equations(), coordinates());
    auto add = [&](int row, int point, const Vector2d& gradient) {
        const int c = coordinate_[static_cast<std::size_t>(point)];
        if (c >= 0) J.block<1, 2>(row, c) += gradient.transpose();
    };
    const Vector2d e(std::cos(phi), std::sin(phi));
    for (int i = 0; i < equations(); ++i) {
        const PlanarConstraint& k = constraints_[static_cast<std::size_t>(i)];
        using K = PlanarConstraint::Kind;
        switch (k.kind) {
            case K::Distance: {
                const Vector2d d = p[k.axis] - p[k.origin];
                Phi(i) = d.squaredNorm() - k.a * k.a;
                add(i, k.axis, 2.0 * d);
                add(i, k.origin, -2.0 * d);
                break;
            }
            case K::FixedInLinkX:
            case K::FixedInLinkY: {
                const Vector2d d = p[k.axis] - p[k.origin];
                const Vector2d r = p[k.point] - p[k.origin] - k.a * d - k.b * rotate90(d);
                // d r / d P = I, d r / d P1 = -(a I + b S), d r / d P0 = (a - 1) I + b S; S = [0 -1; 1 0].
                const int row = k.kind == K::FixedInLinkX ? 0 : 1;
                Phi(i) = r(row);
                const Vector2d unit = row == 0 ? Vector2d(1.0, 0.0) : Vector2d(0.0, 1.0);
                const Vector2d s_row = row == 0 ? Vector2d(0.0, -1.0) : Vector2d(1.0, 0.0);  // row of S
                add(i, k.point, unit);
                add(i, k.axis, -k.a * unit - k.b * s_row);
                add(i, k.origin, (k.a - 1.0) * unit + k.b * s_row);
                break;
            }
            case K::DriverX:
            case K::DriverY: {
                const int row = k.kind == K::DriverX ? 0 : 1;
                Phi(i) = (p[k.axis] - p[k.origin] - k.a * e)(row);
                const Vector2d unit = row == 0 ? Vector2d(1.0, 0.0) : Vector2d(0.0, 1.0);
                add(i, k.axis, unit);
                add(i, k.origin, -unit);
                break;
            }
            case K::OnLine: {
                const PlanarSlide& s = linkage_.slides[static_cast<std::size_t>(k.slide)];
                const Vector2d v = line_vector(k.slide, p), w = p[k.point] - line_point(k.slide, p);
                Phi(i) = cross(v, w);
                const Vector2d dw(-v.y(), v.x()), dv(w.y(), -w.x());
                add(i, k.point, dw);
                if (s.along != kGroundBody) {
                    add(i, s.line[1], dv);
                    add(i, s.line[0], -dv - dw);
                }
                break;
            }
            case K::KeepsDirection: {
                const PlanarSlide& s = linkage_.slides[static_cast<std::size_t>(k.slide)];
                const Vector2d v = line_vector(k.slide, p), f = p[k.axis] - p[k.origin];
                Phi(i) = k.a * cross(v, f) - k.b * v.dot(f);
                const Vector2d df = k.a * Vector2d(-v.y(), v.x()) - k.b * v;
                const Vector2d dv = k.a * Vector2d(f.y(), -f.x()) - k.b * f;
                add(i, k.axis, df);
                add(i, k.origin, -df);
                if (s.along != kGroundBody) {
                    add(i, s.line[1], dv);
                    add(i, s.line[0], -dv);
                }
                break;
            }
        }
    }
}

void PlanarConstraints::driver_rate(double phi, double omega, Eigen::VectorXd& rhs) const {
    // Phi_q dq = -dPhi/dphi omega; only the driver's rows depend on phi: -l (-sin phi, cos phi).
    rhs.setZero(equations());
    for (int i = 0; i < equations(); ++i) {
        const PlanarConstraint& k = constraints_[static_cast<std::size_t>(i)];
        if (k.kind == PlanarConstraint::Kind::DriverX) rhs(i) = -k.a * omega * std::sin(phi);
        if (k.kind == PlanarConstraint::Kind::DriverY) rhs(i) = k.a * omega * std::cos(phi);
    }
}

void PlanarConstraints::acceleration_rhs(std::span<const Vector2d> v, double phi, double omega, Eigen::VectorXd& rhs) const {
    // Eq. 4: Phi_q ddq = -(terms of d^2 Phi / dt^2 that are quadratic in the velocities), with dd(phi) = 0.
    rhs.setZero(equations());
    for (int i = 0; i < equations(); ++i) {
        const PlanarConstraint& k = constraints_[static_cast<std::size_t>(i)];
        using K = PlanarConstraint::Kind;
        switch (k.kind) {
            case K::Distance: rhs(i) = -2.0 * (v[k.axis] - v[k.origin]).squaredNorm(); break;
            case K::FixedInLinkX:
            case K::FixedInLinkY: break;  // linear in the coordinates
            case K::DriverX: rhs(i) = -k.a * omega * omega * std::cos(phi); break;
            case K::DriverY: rhs(i) = -k.a * omega * omega * std::sin(phi); break;
            case K::OnLine: {
                const PlanarSlide& s = linkage_.slides[static_cast<std::size_t>(k.slide)];
                if (s.along == kGroundBody) break;
                const Vector2d dv = v[s.line[1]] - v[s.line[0]], dw = v[k.point] - v[s.line[0]];
                rhs(i) = -2.0 * cross(dv, dw);
                break;
            }
            case K::KeepsDirection: {
                const PlanarSlide& s = linkage_.slides[static_cast<std::size_t>(k.slide)];
                if (s.along == kGroundBody) break;
                const Vector2d dv = v[s.line[1]] - v[s.line[0]], df = v[k.axis] - v[k.origin];
                rhs(i) = -2.0 * (k.a * cross(dv, df) - k.b * dv.dot(df));
                break;
            }
        }
    }
}

namespace {

// Newton-Raphson and the velocity and acceleration solves of one state, continued along the turn. Every
// vector and matrix a step needs (the trial coordinates, Phi, its Jacobian and LU factors, the right-hand
// sides, the points) is sized once here and reused, so that no Newton step allocates.
class Continuation {
public:
    Continuation(const PlanarLinkage& linkage, double omega)
        : c_(linkage),
          omega_(omega),
          trial_(c_.coordinates()),
          step_(c_.coordinates()),
          dq_next_(c_.coordinates()),
          ddq_next_(c_.coordinates()),
          Phi_(c_.equations()),
          rhs_(c_.equations()),
          J_(c_.equations(), c_.coordinates()),
          lu_(c_.coordinates()) {
        std::vector<Vector2d> pose;
        for (const PlanarPoint& p : linkage.points) pose.push_back(p.position);
        trial_ = c_.coordinates_at(pose);
        q_ = dq_ = ddq_ = trial_;
        c_.positions(trial_, p_);
        c_.positions(trial_, velocity_);
        if (!solve(c_.crank_angle_at_pose())) throw std::runtime_error("the drawn pose does not satisfy its own constraints");
    }

    const PlanarConstraints& constraints() const { return c_; }
    double angle() const { return phi_; }
    const Eigen::VectorXd& q() const { return q_; }

    // From the current state to crank angle phi (ahead of it, within a few degrees): a Taylor prediction, then
    // Newton; false where Newton does not converge.
    bool advance(double phi) {
        const double dt = (phi - phi_) / omega_;
        trial_ = q_ + dq_ * dt + 0.5 * ddq_ * dt * dt;
        return solve(phi);
    }

    // The state's motion into m: every point's position, velocity and acceleration, and each slide's direction.
    void motion(PlanarMotionState& m) const {
        m.crank_angle = phi_;
        c_.positions(q_, m.position);
        c_.positions(dq_, m.velocity);
        c_.positions(ddq_, m.acceleration);
        for (std::size_t p = 0; p < m.position.size(); ++p)
            if (c_.coordinate_of(static_cast<int>(p)) < 0) m.velocity[p] = m.acceleration[p] = Vector2d::Zero();
        m.direction.resize(c_.linkage().slides.size());
        for (std::size_t s = 0; s < m.direction.size(); ++s) m.direction[s] = c_.line_direction(static_cast<int>(s), m.position);
    }

    // The conditioning of the row-normalised Jacobian at the current state, and the constraint nearest
    // the singular direction.
    std::pair<double, int> conditioning() const {
        Eigen::MatrixXd J = J_;
        for (int i = 0; i < J.rows(); ++i) {
            const double norm = J.row(i).norm();
            if (norm > 0.0) J.row(i) /= norm;
        }
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullU);
        const auto& sigma = svd.singularValues();
        const Eigen::Index last = sigma.size() - 1;
        Eigen::Index worst = 0;
        svd.matrixU().col(last).cwiseAbs().maxCoeff(&worst);
        return {sigma(0) > 0.0 ? sigma(last) / sigma(0) : 0.0, static_cast<int>(worst)};
    }

private:
    // Newton from trial_ at crank angle phi, then the velocity and acceleration solves with the converged
    // Jacobian; the state moves to the solution only where all three succeed.
    bool solve(double phi) {
        const double converged = 1e-8 * c_.length_scale();
        double last = std::numeric_limits<double>::infinity();
        for (int iteration = 0; iteration < 50 && !(last < converged); ++iteration) {
            c_.positions(trial_, p_);
            c_.evaluate(p_, phi, Phi_, J_);
            lu_.compute(J_);
            step_ = lu_.solve(Phi_);  // the Newton step is minus this
            if (!step_.allFinite()) return false;
            trial_ -= step_;
            last = step_.lpNorm<Eigen::Infinity>();
        }
        if (!(last < converged)) return false;
        // Phi_q at the solution; Newton's last step put q at rounding.
        c_.positions(trial_, p_);
        c_.evaluate(p_, phi, Phi_, J_);
        lu_.compute(J_);
        c_.driver_rate(phi, omega_, rhs_);
        dq_next_ = lu_.solve(rhs_);
        c_.positions(dq_next_, velocity_);
        for (std::size_t k = 0; k < velocity_.size(); ++k)
            if (c_.coordinate_of(static_cast<int>(k)) < 0) velocity_[k] = Vector2d::Zero();
        c_.acceleration_rhs(velocity_, phi, omega_, rhs_);
        ddq_next_ = lu_.solve(rhs_);
        if (!trial_.allFinite() || !dq_next_.allFinite() || !ddq_next_.allFinite()) return false;
        q_.swap(trial_), dq_.swap(dq_next_), ddq_.swap(ddq_next_), phi_ = phi;
        return true;
    }

    PlanarConstraints c_;
    double omega_;
    Eigen::VectorXd q_, dq_, ddq_;  // the current state
    double phi_ = 0.0;
    // A step's workspace.
    Eigen::VectorXd trial_, step_, dq_next_, ddq_next_, Phi_, rhs_;
    Eigen::MatrixXd J_;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
    std::vector<Vector2d> p_, velocity_;
};

// The widest crank step a prediction is tried over [rad], and the narrowest it is halved to.
constexpr double kMaxStep = 5.0 * std::numbers::pi / 180.0;
constexpr double kMinStep = 1e-6 * std::numbers::pi / 180.0;

// Advances `c` to angle `target` (ahead of it) in steps of at most kMaxStep, halved where Newton fails;
// false where even kMinStep fails.
bool continue_to(Continuation& c, double target) {
    while (c.angle() < target) {
        double step = std::min(kMaxStep, target - c.angle());
        while (!c.advance(step >= target - c.angle() ? target : c.angle() + step)) {
            step *= 0.5;
            if (step < kMinStep) return false;
        }
    }
    return true;
}

std::string degrees(double phi) {
    const double deg = std::fmod(phi * 180.0 / std::numbers::pi, 360.0);
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", deg < 0 ? deg + 360.0 : deg);
    return text;
}

}  // namespace

std::optional<std::string> planar_pose_problem(const PlanarLinkage& linkage) {
    const PlanarConstraints c(linkage);
    std::vector<Vector2d> pose;
    for (const PlanarPoint& p : linkage.points) pose.push_back(p.position);
    Eigen::VectorXd Phi;
    Eigen::MatrixXd J;
    c.evaluate(pose, c.crank_angle_at_pose(), Phi, J);
    if (c.equations() != c.coordinates())
        return "the constraints (" + std::to_string(c.equations() - 1) + " and the driver) do not match the " +
               std::to_string(c.coordinates()) + " coordinates of the moving points";
    for (int i = 0; i < J.rows(); ++i)
        if (J.row(i).norm() > 0.0) J.row(i) /= J.row(i).norm();
    Eigen::FullPivLU<Eigen::MatrixXd> rank(J);
    rank.setThreshold(1e-10);
    if (rank.rank() < c.equations()) {
        const int redundant = c.equations() - static_cast<int>(rank.rank());
        return "the constraints are redundant or inconsistent at the drawn pose (the Jacobian has rank " +
               std::to_string(rank.rank()) + " of " + std::to_string(c.equations()) + ": " + std::to_string(redundant) +
               (redundant == 1 ? " constraint depends" : " constraints depend") +
               " on the others), so some joint loads are not determined";
    }
    return std::nullopt;
}

std::optional<PlanarTurnProblem> planar_turn_problem(const PlanarLinkage& linkage, double step_deg) {
    Continuation c(linkage, 1.0);
    const double start = c.angle(), step = step_deg * std::numbers::pi / 180.0;
    const Eigen::VectorXd q0 = c.q();
    auto joint_of = [&](int constraint) {
        return linkage.points[static_cast<std::size_t>(c.constraints().constraints()[static_cast<std::size_t>(constraint)].point)].name;
    };
    const int steps = static_cast<int>(std::ceil(360.0 / step_deg));
    for (int k = 0; k <= steps; ++k) {
        const double target = k == steps ? start + 2.0 * std::numbers::pi : start + k * step;
        if (!continue_to(c, target)) {
            const auto [margin, worst] = c.conditioning();
            (void)margin;
            return PlanarTurnProblem{PlanarTurnProblem::Kind::Locks, c.angle() * 180.0 / std::numbers::pi, joint_of(worst), 0.0};
        }
        const auto [margin, worst] = c.conditioning();
        if (!(margin >= kPlanarToggleMargin))
            return PlanarTurnProblem{PlanarTurnProblem::Kind::Toggle, c.angle() * 180.0 / std::numbers::pi, joint_of(worst), margin};
    }
    if (!((c.q() - q0).lpNorm<Eigen::Infinity>() <= 1e-6 * c.constraints().length_scale()))
        return PlanarTurnProblem{PlanarTurnProblem::Kind::Returns, start * 180.0 / std::numbers::pi, "", 0.0};
    return std::nullopt;
}

std::vector<PlanarMotionState> planar_sweep(const PlanarLinkage& linkage, std::span<const double> angles, double omega) {
    Continuation c(linkage, omega);
    const double start = c.angle(), turn = 2.0 * std::numbers::pi;
    // Each state's angle ahead of the pose, in [0, 2 pi): solved in that order, counter-clockwise.
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t j = 0; j < angles.size(); ++j) {
        double ahead = std::fmod(angles[j] - start, turn);
        if (ahead < 0.0) ahead += turn;
        order.push_back({ahead, j});
    }
    std::stable_sort(order.begin(), order.end());
    std::vector<PlanarMotionState> out(angles.size());
    for (const auto& [ahead, j] : order) {
        if (!continue_to(c, start + ahead))
            throw std::runtime_error("the position analysis did not converge at crank angle " + degrees(start + ahead) + " deg");
        c.motion(out[j]);
        out[j].crank_angle = angles[j];
    }
    return out;
}

}  // namespace equibal
