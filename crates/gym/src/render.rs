//! Frames of a world for `render_mode="rgb_array"`: the field from above, drawn by a
//! raster library (tiny-skia) into RGB pixels, north up as the field's y axis.

use hymas_sim::{FieldGeometry, SimConfig, Team, WorldState};
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

/// Pixels a metre.
const SCALE: f32 = 400.0;
/// The margin around the walls (m), wide enough for the goals.
const MARGIN: f64 = 0.12;

/// An RGB image, row after row from the top.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `height x width x 3` bytes.
    pub rgb: Vec<u8>,
}

/// `state` on `field`, each robot a square of its type's size and the ball of its radius
/// in `sim`, the simulator's parameters the world was made with.
pub fn render(state: &WorldState, field: &FieldGeometry, sim: &SimConfig) -> Frame {
    let (hl, hw) = (field.length / 2.0, field.width / 2.0);
    let width = ((field.length + 2.0 * MARGIN) as f32 * SCALE).round() as u32;
    let height = ((field.width + 2.0 * MARGIN) as f32 * SCALE).round() as u32;
    let mut pixmap = Pixmap::new(width, height).expect("a field is a few hundred pixels");
    pixmap.fill(Color::from_rgba8(40, 40, 40, 255));
    // World metres to pixels: x right, y up.
    let to = Transform::from_row(
        SCALE,
        0.0,
        0.0,
        -SCALE,
        ((hl + MARGIN) as f32) * SCALE,
        ((hw + MARGIN) as f32) * SCALE,
    );
    draw_field(&mut pixmap, field, to);
    for robot in &state.robots {
        let colour = match robot.id.team {
            Team::Blue => paint(40, 90, 230),
            Team::Yellow => paint(240, 200, 40),
        };
        let p = robot.pose;
        let at = to
            .pre_translate(p.x as f32, p.y as f32)
            .pre_rotate(p.theta.to_degrees() as f32);
        let robot_size = sim
            .robot_type(&robot.robot_type)
            .expect("a world's robots are of its config's types")
            .size;
        let half = robot_size / 2.0;
        pixmap.fill_rect(
            rect(-half, -half, robot_size, robot_size),
            &colour,
            at,
            None,
        );
        // Its front, where it drives.
        pixmap.fill_rect(
            rect(half * 0.5, -half * 0.8, half * 0.5, half * 1.6),
            &paint(250, 250, 250),
            at,
            None,
        );
    }
    let mut ball = PathBuilder::new();
    let [bx, by] = state.ball.position;
    ball.push_circle(bx as f32, by as f32, sim.ball.radius as f32);
    if let Some(ball) = ball.finish() {
        pixmap.fill_path(&ball, &paint(250, 120, 20), FillRule::Winding, to, None);
    }
    let rgb = pixmap
        .pixels()
        .iter()
        .flat_map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue()]
        })
        .collect();
    Frame { width, height, rgb }
}

fn paint(r: u8, g: u8, b: u8) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color_rgba8(r, g, b, 255);
    paint
}

fn rect(x: f64, y: f64, w: f64, h: f64) -> Rect {
    Rect::from_xywh(x as f32, y as f32, w as f32, h as f32).expect("positive sizes")
}

/// The goals, the carpet and the white lines.
fn draw_field(pixmap: &mut Pixmap, field: &FieldGeometry, to: Transform) {
    let (hl, hw) = (field.length / 2.0, field.width / 2.0);
    let (gw, gd) = (field.goal_width, field.goal_depth);
    for x in [-hl - gd, hl] {
        pixmap.fill_rect(rect(x, -gw / 2.0, gd, gw), &paint(120, 120, 120), to, None);
    }
    pixmap.fill_rect(
        rect(-hl, -hw, field.length, field.width),
        &paint(20, 110, 50),
        to,
        None,
    );
    let mut lines = PathBuilder::new();
    lines.push_rect(rect(-hl, -hw, field.length, field.width));
    lines.move_to(0.0, -hw as f32);
    lines.line_to(0.0, hw as f32);
    lines.push_circle(0.0, 0.0, field.center_circle_radius as f32);
    let stroke = Stroke {
        width: 0.008,
        ..Stroke::default()
    };
    if let Some(lines) = lines.finish() {
        pixmap.stroke_path(&lines, &paint(235, 235, 235), &stroke, to, None);
    }
}
