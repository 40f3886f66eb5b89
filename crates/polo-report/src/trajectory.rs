//! A static SVG of a match: the tank, the gate and the paths of the fish and the disk.

use std::fmt::Write as _;

use super::svg::{num, xml_escape};
use super::{ReplayScene, ReportError};

/// Pixels per metre of the trajectory picture.
const PX_PER_M: f64 = 300.0;
/// Free border around the arena, px.
const BORDER: f64 = 30.0;
/// Colour of the disk and its path.
const DISK_COLOUR: &str = "#f39c12";

/// The paths of every fish (solid, its colour) and of the disk (dashed), with start (circle) and end
/// (square) markers and a legend.
pub fn trajectory_svg(scene: &ReplayScene) -> Result<String, ReportError> {
    scene.validate()?;
    let [hx, hy] = scene.tank_half_extents;
    let xmin = (-hx).min(scene.gate[0]);
    let xmax = hx.max(scene.gate[2]);
    let ymin = (-hy).min(scene.gate[1]);
    let ymax = hy.max(scene.gate[3]);
    let width = (xmax - xmin) * PX_PER_M + 2.0 * BORDER;
    let height = (ymax - ymin) * PX_PER_M + 2.0 * BORDER + 24.0;
    let px = |x: f64| num(BORDER + (x - xmin) * PX_PER_M, 1);
    let py = |y: f64| num(BORDER + 24.0 + (ymax - y) * PX_PER_M, 1);

    let mut svg = String::new();
    let (w, h) = (num(width, 1), num(height, 1));
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Arial, sans-serif" font-size="13">"#
    );
    let _ = writeln!(svg, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r##"<rect x="{}" y="{}" width="{}" height="{}" fill="#cfe8f7" stroke="#20303c" stroke-width="3"/>"##,
        px(-hx),
        py(hy),
        num(2.0 * hx * PX_PER_M, 1),
        num(2.0 * hy * PX_PER_M, 1)
    );
    let g = scene.gate;
    let _ = writeln!(
        svg,
        r##"<rect class="gate" x="{}" y="{}" width="{}" height="{}" fill="#fde7c6" stroke="#8a6d3b" stroke-width="2"/>"##,
        px(g[0]),
        py(g[3]),
        num((g[2] - g[0]) * PX_PER_M, 1),
        num((g[3] - g[1]) * PX_PER_M, 1)
    );

    let disk_path: Vec<[f64; 2]> = scene.steps.iter().map(|f| f.disk).collect();
    write_path(&mut svg, &disk_path, DISK_COLOUR, true, &px, &py);
    for (i, style) in scene.fish.iter().enumerate() {
        let path: Vec<[f64; 2]> = scene.steps.iter().map(|f| f.fish[i].position).collect();
        write_path(&mut svg, &path, &style.colour, false, &px, &py);
    }

    let mut x = BORDER;
    let mut legend = |svg: &mut String, colour: &str, text: &str| {
        let _ = writeln!(
            svg,
            r#"<rect x="{}" y="8" width="14" height="14" fill="{colour}"/><text x="{}" y="20">{}</text>"#,
            num(x, 1),
            num(x + 18.0, 1),
            xml_escape(text)
        );
        x += 30.0 + 8.0 * text.chars().count() as f64;
    };
    for style in &scene.fish {
        legend(&mut svg, &style.colour, &style.label);
    }
    legend(&mut svg, DISK_COLOUR, "disk");
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="20" text-anchor="end">{}</text>"#,
        num(width - BORDER, 1),
        xml_escape(&format!("{}: {}", scene.title, scene.result))
    );
    svg.push_str("</svg>\n");
    Ok(svg)
}

fn write_path(
    svg: &mut String,
    path: &[[f64; 2]],
    colour: &str,
    dashed: bool,
    px: &impl Fn(f64) -> String,
    py: &impl Fn(f64) -> String,
) {
    let dash = if dashed {
        r#" stroke-dasharray="6 4""#
    } else {
        ""
    };
    let _ = write!(
        svg,
        r#"<polyline class="path" fill="none" stroke="{colour}" stroke-width="2"{dash} points=""#
    );
    for (i, p) in path.iter().enumerate() {
        if i > 0 {
            svg.push(' ');
        }
        let _ = write!(svg, "{},{}", px(p[0]), py(p[1]));
    }
    svg.push_str("\"/>\n");
    if let (Some(first), Some(last)) = (path.first(), path.last()) {
        let _ = writeln!(
            svg,
            r##"<circle cx="{}" cy="{}" r="5" fill="{colour}" stroke="#111"/>"##,
            px(first[0]),
            py(first[1])
        );
        let _ = writeln!(
            svg,
            r##"<rect x="{}" y="{}" width="10" height="10" transform="translate(-5 -5)" fill="{colour}" stroke="#111"/>"##,
            px(last[0]),
            py(last[1])
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demo_scene::demo_scene;

    #[test]
    fn one_path_per_fish_and_disk() {
        let scene = demo_scene(30);
        let svg = trajectory_svg(&scene).unwrap();
        assert_eq!(svg.matches("class=\"path\"").count(), 4);
        assert_eq!(svg.matches("<circle").count(), 4);
        assert!(svg.contains("class=\"gate\""));
        let first_path = svg.split("points=\"").nth(1).unwrap();
        let first_path = &first_path[..first_path.find('"').unwrap()];
        assert_eq!(first_path.split(' ').count(), 30);
    }

    #[test]
    fn invalid_scene_is_an_error() {
        let mut scene = demo_scene(3);
        scene.steps[0].disk[0] = f64::INFINITY;
        assert!(trajectory_svg(&scene).is_err());
    }
}
