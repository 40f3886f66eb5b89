//! `rgb_array` frames: the tank, gate, disk and fish drawn by tiny-skia.

use numpy::{PyArray1, PyArray3, PyArrayMethods};
use polo_sim::World;
use pyo3::prelude::*;
use tiny_skia::{Color, FillRule, LineCap, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

use crate::error::value_error;

/// Fish colours: attacker red, blocker blue, defender green (as the replay page).
const FISH_RGB: [[u8; 3]; 3] = [[214, 60, 50], [40, 90, 210], [40, 160, 70]];
/// Largest frame side, pixels.
pub(crate) const MAX_SIDE: u32 = 4096;

fn paint(rgb: [u8; 3]) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(Color::from_rgba8(rgb[0], rgb[1], rgb[2], 255));
    p.anti_alias = true;
    p
}

/// Draws `world` into a `width` x `height` pixmap, the tank (plus the pocket) fitted with a margin.
pub fn draw(world: &World, width: u32, height: u32) -> Result<Pixmap, String> {
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!(
            "frame size {width} x {height} must be 1..={MAX_SIDE} pixels per side"
        ));
    }
    let mut pixmap = Pixmap::new(width, height).ok_or("cannot allocate the frame")?;
    pixmap.fill(Color::from_rgba8(30, 30, 40, 255));
    let c = world.config();
    let (length, tank_width) = (c.tank.length, c.tank.width);
    let depth = c.gate.depth;
    let margin = 0.05;
    let span_x = length + depth + 2.0 * margin;
    let span_y = tank_width + 2.0 * margin;
    let scale = (f64::from(width) / span_x).min(f64::from(height) / span_y);
    // World (m, y up, origin at the tank centre) to pixels (y down), centred.
    let ox = 0.5 * f64::from(width) - scale * 0.5 * depth;
    let oy = 0.5 * f64::from(height);
    let to_px = |x: f64, y: f64| ((ox + scale * x) as f32, (oy - scale * y) as f32);
    let rect = |x0: f64, y0: f64, x1: f64, y1: f64| {
        let (ax, ay) = to_px(x0, y1);
        let (bx, by) = to_px(x1, y0);
        Rect::from_ltrb(ax, ay, bx, by)
    };
    let water = paint([180, 215, 235]);
    if let Some(r) = rect(
        -0.5 * length,
        -0.5 * tank_width,
        0.5 * length,
        0.5 * tank_width,
    ) {
        pixmap.fill_rect(r, &water, Transform::identity(), None);
    }
    let half_gate = 0.5 * c.gate.width;
    if let Some(r) = rect(0.5 * length, -half_gate, 0.5 * length + depth, half_gate) {
        pixmap.fill_rect(r, &paint([235, 235, 200]), Transform::identity(), None);
    }
    let circle = |pixmap: &mut Pixmap, x: f64, y: f64, radius: f64, rgb: [u8; 3]| {
        let (cx, cy) = to_px(x, y);
        let r = (scale * radius).max(0.5) as f32;
        if let Some(path) = PathBuilder::from_circle(cx, cy, r) {
            pixmap.fill_path(
                &path,
                &paint(rgb),
                FillRule::Winding,
                Transform::identity(),
                None,
            );
        }
    };
    for sign in [-1.0, 1.0] {
        let post = c.gate.post_radius;
        circle(
            &mut pixmap,
            0.5 * length,
            sign * (half_gate + post),
            post,
            [90, 90, 90],
        );
    }
    let disk = world.disk_state().position;
    circle(&mut pixmap, disk.x, disk.y, c.disk.radius, [245, 190, 20]);
    for (fish, rgb) in FISH_RGB.iter().enumerate() {
        for (a, b, radius) in world.fish_segments(fish) {
            let mut pb = PathBuilder::new();
            let (ax, ay) = to_px(a.x, a.y);
            let (bx, by) = to_px(b.x, b.y);
            pb.move_to(ax, ay);
            pb.line_to(bx, by);
            let Some(path) = pb.finish() else { continue };
            let stroke = Stroke {
                width: (2.0 * scale * radius).max(1.0) as f32,
                line_cap: LineCap::Round,
                ..Stroke::default()
            };
            pixmap.stroke_path(&path, &paint(*rgb), &stroke, Transform::identity(), None);
        }
    }
    Ok(pixmap)
}

/// The frame as a numpy array of shape (height, width, 3), uint8 RGB.
pub fn rgb<'py>(
    py: Python<'py>,
    world: &World,
    width: u32,
    height: u32,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let pixmap = draw(world, width, height).map_err(value_error)?;
    // Every pixel is opaque, so the premultiplied RGBA bytes are the colour.
    let rgb: Vec<u8> = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    let array = PyArray1::from_vec(py, rgb);
    array.reshape([height as usize, width as usize, 3])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_show_the_water_and_the_three_fish_and_reject_bad_sizes() {
        let world = World::new(polo_sim::WorldConfig::calm()).unwrap();
        let pixmap = draw(&world, 300, 200).unwrap();
        let pixels: Vec<[u8; 3]> = pixmap
            .data()
            .chunks_exact(4)
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        assert!(pixels.contains(&[180, 215, 235]), "water");
        for rgb in FISH_RGB {
            assert!(pixels.contains(&rgb), "fish colour {rgb:?}");
        }
        assert!(draw(&world, 0, 10).is_err());
        assert!(draw(&world, 10, MAX_SIDE + 1).is_err());
    }
}
