#pragma once
// What an animation frame shows, as data: the layout of the frame, the mechanism of each design at the
// frame's crank angle, and the GL shapes that draw it. Text and the strip of curves are drawn over the GL
// image by animation_frame.hpp (Cairo/Pango, the figures' layer).
//
// A frame has the initial design on the left and the balanced one on the right, at the same crank angle and
// the same scale, over a strip with the three curves of Fig. 3. In each panel: the slide guide and the
// ground pivot, the links and the slider, each designed link's equimomental triangle (three discs of equal
// mass at its vertices, its edges, its centre of mass; Sec. 2) turning with the link, the whole mechanism's
// centre of mass and its locus over the turn, and the load the mechanism puts on its base (Eq. 5) reduced to
// the origin, as the strip plots it: the shaking force as an arrow from the origin (one scale for both
// panels) and the shaking moment about the origin as an arc around it (one scale too). The view holds the
// origin and its dial even where the linkage lies away from it.
//
// Frame k of n is at crank angle 360 k / n degrees (one turn, the last frame one step before the first, so
// that the animation loops). The solution's states need not fall on those angles: positions and loads are
// interpolated linearly between the two states around the angle (at the default 1-degree states, a
// sub-pixel error).
#include <array>
#include <vector>

#include "core/planar.hpp"
#include "core/solution.hpp"
#include "gl/shapes.hpp"
#include "../plot/style.hpp"

namespace equibal::render {

inline constexpr int kInitialPanel = 0;
inline constexpr int kBalancedPanel = 1;

// A rectangle of the frame in pixels (y down).
struct PixelBox {
    double x = 0, y = 0, width = 0, height = 0;
    double right() const { return x + width; }
    double bottom() const { return y + height; }
};

// One design at one crank angle.
struct DesignPose {
    std::vector<Vector2d> points;        // Solution::points, in order [m]
    std::vector<Vector2d> point_masses;  // DesignSolution::point_masses, in order [m]
    Vector2d centre_of_mass;             // of the whole moving mechanism [m]
    Screw shaking;                       // the shaking screw as the solution has it (moment about the origin)
    Vector2d force;                      // shaking force on the base [N]
    double moment = 0.0;                 // shaking moment about the origin, tau_sh [N m], counter-clockwise
};

class AnimationScene {
public:
    // Throws std::invalid_argument for fewer than 2 frames, a frame smaller than 64 x 64, or a solution
    // without states, a fixed point or point masses.
    AnimationScene(const Solution& solution, int frames, int width, int height);

    const Solution& solution() const { return solution_; }
    int frames() const { return frames_; }
    int width() const { return width_; }
    int height() const { return height_; }
    double crank_angle_deg(int frame) const;

    // Every size in the frame scales with its height: one "unit" is a pixel of a 720-pixel-tall frame.
    double unit() const { return unit_; }
    const PixelBox& panel(int design) const { return panels_[static_cast<std::size_t>(design)]; }
    const PixelBox& title_band() const { return title_band_; }
    const PixelBox& legend_band() const { return legend_band_; }
    const PixelBox& strip() const { return strip_; }

    const DesignSolution& design(int panel) const;
    const Colour& colour(int panel) const;

    // A point of the world [m] in a panel's pixels.
    gl::Point to_pixel(int panel, const Vector2d& world) const;
    double pixels_per_metre() const { return scale_; }
    // Arrow length per newton [px / N], arc sweep per newton metre [rad / (N m)]: the same in both panels.
    double force_scale() const { return force_scale_; }
    double moment_scale() const { return moment_scale_; }
    double largest_force() const { return largest_force_; }    // over both designs and every state [N]
    double largest_moment() const { return largest_moment_; }  // [N m], about the origin
    // The index in Solution::points of the first ground pivot: a fixed guide is hatched on the side away from it.
    int pivot() const { return pivot_; }

    DesignPose pose(int panel, int frame) const;

    // The radius in pixels of a point mass's disc: area proportional to mass, the heaviest 9 units across
    // whatever the unit of mass (a massless point, such as a slider without mass, is no disc).
    float disc_radius(double mass) const;
    double heaviest_point_mass() const { return heaviest_point_mass_; }  // over both designs [kg]

    // What does not move, drawn under every frame: the slide guide, the ground pivots, the crank's circle, the
    // centre of mass's locus and the moment's dial around the origin, in both panels.
    gl::ShapeList background_shapes() const;
    // The GL part of frame k over the background: both panels' mechanisms and loads.
    gl::ShapeList shapes(int frame) const;

private:
    void add_background(gl::ShapeList& shapes, int panel) const;
    void add_mechanism(gl::ShapeList& shapes, int panel, int frame) const;
    gl::Bounds clip_box(int panel) const;

    Solution solution_;
    int frames_, width_, height_;
    double unit_;
    std::array<PixelBox, 2> panels_;
    PixelBox title_band_, legend_band_, strip_;
    Vector2d world_centre_;
    double scale_ = 1.0;  // [px / m]
    int pivot_ = 0;
    double force_scale_ = 0.0, moment_scale_ = 0.0;
    double largest_force_ = 0.0, largest_moment_ = 0.0;
    double heaviest_point_mass_ = 0.0;
};

}  // namespace equibal::render
