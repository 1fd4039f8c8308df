#pragma once
// An independent reference for any planar linkage, written in another formulation than the solver's:
// absolute coordinates (x, y, theta) per link (its first point and its frame's angle), joint constraints
// between link frames, Newton-Raphson with its own Jacobian, and Newton-Euler link by link (forces about
// each link's centre of mass, m r^2 about it) with every joint force and the motor torque as unknowns.
// It reads the linkage's input data (core/planar_linkage.hpp's plain structs) and nothing of the solver:
// no natural coordinates, no point masses, no Davies network, no regressor.
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/planar_linkage.hpp"

namespace equibal::test {

class AbsoluteCoordinates {
public:
    // The body of each joint in this reference: index -1 is the ground, i >= 0 link i.
    struct Pair {  // a revolute pair at a point: the hub's (first body's) force on the other body
        std::string name;
        int hub, other, point;
    };

    explicit AbsoluteCoordinates(const PlanarLinkage& l) : l_(l), n_(static_cast<int>(l.links.size())) {
        // The drawn pose's frames: a link's angle from its first two points; a block's, its line's angle.
        q0_.resize(3 * n_);
        for (int i = 0; i < n_; ++i) {
            const PlanarLink& link = l.links[static_cast<std::size_t>(i)];
            const Vector2d o = at(link.points[0]);
            q0_.segment<2>(3 * i) = o;
            q0_(3 * i + 2) = link.points.size() >= 2 ? angle(at(link.points[1]) - o) : 0.0;
        }
        for (const PlanarSlide& s : l.slides)
            if (l.links[static_cast<std::size_t>(s.block)].points.size() == 1)
                q0_(3 * s.block + 2) = angle(line_direction_at_pose(s));
        // Local coordinates of every point of every link.
        for (int i = 0; i < n_; ++i) {
            std::vector<Vector2d> local;
            for (int p : l.links[static_cast<std::size_t>(i)].points) local.push_back(to_local(i, at(p)));
            local_.push_back(local);
        }
        // Revolute pairs: the bodies through each point, the ground first, the first one the hub.
        for (std::size_t p = 0; p < l.points.size(); ++p) {
            std::vector<int> bodies;
            if (l.points[p].ground) bodies.push_back(-1);
            for (int i = 0; i < n_; ++i)
                for (int k : l.links[static_cast<std::size_t>(i)].points)
                    if (k == static_cast<int>(p)) bodies.push_back(i);
            for (std::size_t k = 1; k < bodies.size(); ++k)
                pairs_.push_back({bodies.size() == 2 ? l.points[p].name
                                                     : l.points[p].name + "_" + l.links[static_cast<std::size_t>(bodies[k])].name,
                                  bodies[0], bodies[k], static_cast<int>(p)});
        }
        for (const PlanarSlide& s : l.slides) {
            Slide r;
            r.block = s.block;
            r.carrier = s.along;  // -1: the ground
            const Vector2d point = s.along == kGroundBody ? s.line_point : at(s.line[0]);
            const Vector2d u = line_direction_at_pose(s);
            r.point_local = s.along == kGroundBody ? point : to_local(s.along, point);
            r.direction_local = s.along == kGroundBody ? u : rotate(-q0_(3 * s.along + 2), u);
            r.relative_angle = q0_(3 * s.block + 2) - (s.along == kGroundBody ? 0.0 : q0_(3 * s.along + 2));
            slides_.push_back(r);
        }
    }

    struct State {
        Eigen::VectorXd q, dq, ddq;
    };

    // The state at crank angle phi, continued from `from` (the pose when empty) in steps of at most 2 deg.
    std::optional<State> solve(double phi, double omega, const std::optional<State>& from) const {
        State s;
        s.q = from ? from->q : q0_;
        double current = from ? driver_angle(from->q) : q0_(3 * l_.driver + 2);
        double target = phi;
        while (target < current - 1e-12) target += 2.0 * std::numbers::pi;
        const double max_step = 2.0 * std::numbers::pi / 180.0;
        while (true) {
            const double next = std::min(target, current + max_step);
            if (!newton(s.q, next)) return std::nullopt;
            current = next;
            if (current >= target) break;
        }
        const Eigen::MatrixXd J = jacobian(s.q);
        const Eigen::FullPivLU<Eigen::MatrixXd> lu(J);
        Eigen::VectorXd rhs = Eigen::VectorXd::Zero(3 * n_);
        rhs(3 * n_ - 1) = omega;  // the driver's row: theta_d - phi = 0
        s.dq = lu.solve(rhs);
        s.ddq = lu.solve(gamma(s.q, s.dq));
        return s;
    }

    // Newton-Euler on each link. Design z: (r, xC, yC) per designed link, in link order.
    struct Loads {
        std::vector<Vector2d> pair_force;  // per pair: the hub's force on the other body [N]
        std::vector<double> slide_normal, slide_couple;  // per slide: the carrier's on the block, along S u
        double motor_torque = 0.0;
        Screw shaking = Screw::Zero();     // the moving links' load on the base, moment about the origin
        Screw inertial = Screw::Zero();    // sum over the links of -[G x m a_G + I alpha; m a_G]
        double power = 0.0;                // sum of m v_G . a_G + I omega alpha: the rate of kinetic energy
    };
    Loads loads(const State& s, const Eigen::VectorXd& z) const {
        const int unknowns = 2 * static_cast<int>(pairs_.size()) + 2 * static_cast<int>(slides_.size()) + 1;
        Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3 * n_, unknowns);
        Eigen::VectorXd b = Eigen::VectorXd::Zero(3 * n_);
        std::vector<Vector2d> G(static_cast<std::size_t>(n_));
        Loads out;
        int block = 0;
        for (int i = 0; i < n_; ++i) {
            const PlanarLink& link = l_.links[static_cast<std::size_t>(i)];
            const double theta = s.q(3 * i + 2), w = s.dq(3 * i + 2), alpha = s.ddq(3 * i + 2);
            Vector2d c = Vector2d::Zero();
            double radius = 0.0;
            if (link.points.size() >= 2) {
                radius = z(block), c = Vector2d(z(block + 1), z(block + 2));
                block += 3;
            }
            const Vector2d rho = rotate(theta, c);
            G[static_cast<std::size_t>(i)] = s.q.segment<2>(3 * i) + rho;
            const Vector2d vG = s.dq.segment<2>(3 * i) + w * rotate90(rho);
            const Vector2d aG = s.ddq.segment<2>(3 * i) + alpha * rotate90(rho) - w * w * rho;
            const double I = link.mass * radius * radius;
            // Sum of forces = m aG; sum of moments about G = I alpha.
            b.segment<2>(3 * i) = link.mass * aG;
            b(3 * i + 2) = I * alpha;
            out.inertial -= Screw(cross(G[static_cast<std::size_t>(i)], link.mass * aG) + I * alpha, link.mass * aG.x(),
                                  link.mass * aG.y());
            out.power += link.mass * vG.dot(aG) + I * w * alpha;
        }
        // A force f at point p on body i (i = -1: the ground, no equation).
        auto force_on = [&](int body, int column, const Vector2d& p, const Vector2d& f) {
            if (body < 0) return;
            A(3 * body, column) += f.x();
            A(3 * body + 1, column) += f.y();
            A(3 * body + 2, column) += cross(p - G[static_cast<std::size_t>(body)], f);
        };
        auto couple_on = [&](int body, int column, double c) {
            if (body >= 0) A(3 * body + 2, column) += c;
        };
        int column = 0;
        for (const Pair& pair : pairs_) {
            const Vector2d p = world(s.q, pair.other, local_point(pair.other, pair.point));
            for (int k = 0; k < 2; ++k, ++column) {
                const Vector2d f = k == 0 ? Vector2d(1.0, 0.0) : Vector2d(0.0, 1.0);
                force_on(pair.other, column, p, f);
                force_on(pair.hub, column, p, -f);
            }
        }
        for (std::size_t k = 0; k < slides_.size(); ++k) {
            const Slide& r = slides_[k];
            const Vector2d p = s.q.segment<2>(3 * r.block);
            const Vector2d n = rotate90(direction(s.q, r));
            force_on(r.block, column, p, n);
            force_on(r.carrier, column, p, -n);
            ++column;
            couple_on(r.block, column, 1.0);
            couple_on(r.carrier, column, -1.0);
            ++column;
        }
        couple_on(l_.driver, column, 1.0);  // the motor: the ground's couple on the driver
        const Eigen::VectorXd x = A.fullPivLu().solve(b);
        column = 0;
        for (const Pair& pair : pairs_) {
            const Vector2d f = x.segment<2>(column);
            out.pair_force.push_back(f);
            if (pair.hub < 0) {  // the ground's force on a link: the base carries its opposite
                const Vector2d p = world(s.q, pair.other, local_point(pair.other, pair.point));
                out.shaking -= Screw(cross(p, f), f.x(), f.y());
            }
            column += 2;
        }
        for (const Slide& r : slides_) {
            const double N = x(column), c = x(column + 1);
            out.slide_normal.push_back(N);
            out.slide_couple.push_back(c);
            if (r.carrier < 0) {
                const Vector2d p = s.q.segment<2>(3 * r.block), f = N * rotate90(direction(s.q, r));
                out.shaking -= Screw(cross(p, f) + c, f.x(), f.y());
            }
            column += 2;
        }
        out.motor_torque = x(column);
        out.shaking(0) -= out.motor_torque;
        return out;
    }

    // Link i's angular velocity and acceleration: theta_i' and theta_i''.
    std::pair<double, double> turning(const State& s, int i) const { return {s.dq(3 * i + 2), s.ddq(3 * i + 2)}; }
    // A slide's block's velocity and acceleration along its line, relative to the line's carrier: the first two
    // derivatives of s = u . (P - L), P the block's origin, u and L the line's direction and point, fixed in the
    // carrier: u' = theta' S u, u'' = theta'' S u - theta'^2 u, L'' = r'' + theta'' S R l0 - theta'^2 R l0.
    std::pair<double, double> line_rates(const State& s, int slide) const {
        const Slide& r = slides_[static_cast<std::size_t>(slide)];
        const Vector2d dP = s.dq.segment<2>(3 * r.block), ddP = s.ddq.segment<2>(3 * r.block);
        const Vector2d u = direction(s.q, r);
        if (r.carrier < 0) return {u.dot(dP), u.dot(ddP)};
        const int c = r.carrier;
        const double theta = s.q(3 * c + 2), w = s.dq(3 * c + 2), alpha = s.ddq(3 * c + 2);
        const Vector2d Rl = rotate(theta, r.point_local);
        const Vector2d L = s.q.segment<2>(3 * c) + Rl;
        const Vector2d dL = s.dq.segment<2>(3 * c) + w * rotate90(Rl);
        const Vector2d ddL = s.ddq.segment<2>(3 * c) + alpha * rotate90(Rl) - w * w * Rl;
        const Vector2d du = w * rotate90(u), ddu = alpha * rotate90(u) - w * w * u;
        const Vector2d d = s.q.segment<2>(3 * r.block) - L, dd = dP - dL, ddd = ddP - ddL;
        return {du.dot(d) + u.dot(dd), ddu.dot(d) + 2.0 * du.dot(dd) + u.dot(ddd)};
    }

    const std::vector<Pair>& pairs() const { return pairs_; }
    // Every point's world position in state s (a ground point where it is).
    Vector2d point(const State& s, int p) const {
        for (int i = 0; i < n_; ++i) {
            const auto& pts = l_.links[static_cast<std::size_t>(i)].points;
            for (std::size_t k = 0; k < pts.size(); ++k)
                if (pts[k] == p) return world(s.q, i, local_[static_cast<std::size_t>(i)][k]);
        }
        return at(p);
    }

private:
    struct Slide {
        int block, carrier;
        Vector2d point_local, direction_local;  // in the carrier's frame (the world's for the ground)
        double relative_angle;
    };

    static double angle(const Vector2d& v) { return std::atan2(v.y(), v.x()); }
    static Vector2d rotate(double theta, const Vector2d& v) {
        return {std::cos(theta) * v.x() - std::sin(theta) * v.y(), std::sin(theta) * v.x() + std::cos(theta) * v.y()};
    }
    Vector2d at(int p) const { return l_.points[static_cast<std::size_t>(p)].position; }
    Vector2d to_local(int body, const Vector2d& p) const {
        return rotate(-q0_(3 * body + 2), p - Vector2d(q0_.segment<2>(3 * body)));
    }
    Vector2d world(const Eigen::VectorXd& q, int body, const Vector2d& local) const {
        return q.segment<2>(3 * body) + rotate(q(3 * body + 2), local);
    }
    Vector2d local_point(int body, int p) const {
        const auto& pts = l_.links[static_cast<std::size_t>(body)].points;
        for (std::size_t k = 0; k < pts.size(); ++k)
            if (pts[k] == p) return local_[static_cast<std::size_t>(body)][k];
        return Vector2d::Zero();
    }
    Vector2d line_direction_at_pose(const PlanarSlide& s) const {
        return s.along == kGroundBody ? s.line_direction : Vector2d((at(s.line[1]) - at(s.line[0])).normalized());
    }
    Vector2d direction(const Eigen::VectorXd& q, const Slide& r) const {
        return r.carrier < 0 ? r.direction_local : rotate(q(3 * r.carrier + 2), r.direction_local);
    }
    double driver_angle(const Eigen::VectorXd& q) const { return q(3 * l_.driver + 2); }

    // The equations in a fixed order: revolute pairs (2 each), slides (on the line, the angle), the driver.
    Eigen::VectorXd residual(const Eigen::VectorXd& q, double phi) const {
        Eigen::VectorXd r(3 * n_);
        int row = 0;
        for (const Pair& pair : pairs_) {
            const Vector2d a = pair.hub < 0 ? at(pair.point) : world(q, pair.hub, local_point(pair.hub, pair.point));
            r.segment<2>(row) = world(q, pair.other, local_point(pair.other, pair.point)) - a;
            row += 2;
        }
        for (const Slide& s : slides_) {
            const Vector2d L = s.carrier < 0 ? s.point_local : world(q, s.carrier, s.point_local);
            r(row++) = rotate90(direction(q, s)).dot(Vector2d(q.segment<2>(3 * s.block)) - L);
            r(row++) = q(3 * s.block + 2) - (s.carrier < 0 ? 0.0 : q(3 * s.carrier + 2)) - s.relative_angle;
        }
        r(row) = driver_angle(q) - phi;
        return r;
    }

    Eigen::MatrixXd jacobian(const Eigen::VectorXd& q) const {
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * n_, 3 * n_);
        int row = 0;
        // d/dq of r_i + R(theta_i) s: identity in r_i, S R s in theta_i.
        auto point_rows = [&](int body, const Vector2d& local, double sign) {
            if (body < 0) return;
            J.block<2, 2>(row, 3 * body) += sign * Eigen::Matrix2d::Identity();
            J.block<2, 1>(row, 3 * body + 2) += sign * rotate90(rotate(q(3 * body + 2), local));
        };
        for (const Pair& pair : pairs_) {
            point_rows(pair.other, local_point(pair.other, pair.point), 1.0);
            point_rows(pair.hub, pair.hub < 0 ? Vector2d::Zero() : local_point(pair.hub, pair.point), -1.0);
            row += 2;
        }
        for (const Slide& s : slides_) {
            const Vector2d n = rotate90(direction(q, s));
            J.block<1, 2>(row, 3 * s.block) = n.transpose();
            if (s.carrier >= 0) {
                const Vector2d w = Vector2d(q.segment<2>(3 * s.block)) - world(q, s.carrier, s.point_local);
                const double theta = q(3 * s.carrier + 2);
                J.block<1, 2>(row, 3 * s.carrier) = -n.transpose();
                // d n / d theta = -R u; d w / d theta = -S R l0.
                J(row, 3 * s.carrier + 2) = -direction(q, s).dot(w) - n.dot(rotate90(rotate(theta, s.point_local)));
            }
            ++row;
            J(row, 3 * s.block + 2) = 1.0;
            if (s.carrier >= 0) J(row, 3 * s.carrier + 2) = -1.0;
            ++row;
        }
        J(row, 3 * l_.driver + 2) = 1.0;
        return J;
    }

    // gamma = Phi_q ddq: minus the velocity terms of the constraints' second derivatives.
    Eigen::VectorXd gamma(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const {
        Eigen::VectorXd g = Eigen::VectorXd::Zero(3 * n_);
        int row = 0;
        // d2/dt2 of R(theta) s has the velocity term -theta'^2 R s.
        auto centripetal = [&](int body, const Vector2d& local) -> Vector2d {
            if (body < 0) return Vector2d::Zero();
            const double w = dq(3 * body + 2);
            return -w * w * rotate(q(3 * body + 2), local);
        };
        for (const Pair& pair : pairs_) {
            g.segment<2>(row) = -(centripetal(pair.other, local_point(pair.other, pair.point)) -
                                  (pair.hub < 0 ? Vector2d::Zero() : centripetal(pair.hub, local_point(pair.hub, pair.point))));
            row += 2;
        }
        for (const Slide& s : slides_) {
            if (s.carrier >= 0) {
                // f = n . w, n = S R u, w = r_b - r_c - R l0. Velocity terms of f'':
                // -theta'^2 n . w + 2 n' . w' + n . (theta'^2 R l0), n' = -theta' R u, w' = v_b - v_c - theta' S R l0.
                const double theta = q(3 * s.carrier + 2), w_c = dq(3 * s.carrier + 2);
                const Vector2d u = direction(q, s), n = rotate90(u), Rl = rotate(theta, s.point_local);
                const Vector2d w = Vector2d(q.segment<2>(3 * s.block)) - Vector2d(q.segment<2>(3 * s.carrier)) - Rl;
                const Vector2d dw = Vector2d(dq.segment<2>(3 * s.block)) - Vector2d(dq.segment<2>(3 * s.carrier)) - w_c * rotate90(Rl);
                const Vector2d dn = -w_c * u;
                g(row) = -(-w_c * w_c * n.dot(w) + 2.0 * dn.dot(dw) + n.dot(w_c * w_c * Rl));
            }
            row += 2;
        }
        return g;
    }

    bool newton(Eigen::VectorXd& q, double phi) const {
        for (int iteration = 0; iteration < 30; ++iteration) {
            const Eigen::VectorXd r = residual(q, phi);
            const Eigen::VectorXd delta = jacobian(q).fullPivLu().solve(-r);
            q += delta;
            if (!q.allFinite()) return false;
            if (delta.lpNorm<Eigen::Infinity>() < 1e-13) return residual(q, phi).lpNorm<Eigen::Infinity>() < 1e-11;
        }
        return residual(q, phi).lpNorm<Eigen::Infinity>() < 1e-11;
    }

    const PlanarLinkage& l_;
    int n_;
    Eigen::VectorXd q0_;
    std::vector<std::vector<Vector2d>> local_;
    std::vector<Pair> pairs_;
    std::vector<Slide> slides_;
};

}  // namespace equibal::test
