//! The one palette: every picture takes its colours from here.

use plotters::style::RGBColor;

/// Colours of the runs, in run order (the reference first), cycled.
pub const RUN_COLORS: [RGBColor; 6] = [
    RGBColor(40, 40, 40),
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Colour and line width of run `i`: the reference widest, then thinner.
pub fn run_style(i: usize) -> (RGBColor, u32) {
    (RUN_COLORS[i % RUN_COLORS.len()], [4, 2, 1][i.min(2)])
}

/// A lighter shade of run `i`'s colour (its angular momentum).
pub fn run_light(i: usize) -> RGBColor {
    let RGBColor(r, g, b) = run_style(i).0;
    let l = |c: u8| c + (255 - c) / 2;
    RGBColor(l(r), l(g), l(b))
}
/// Colour of the reference.
pub const REF_COLOR: RGBColor = RGBColor(44, 160, 44);
/// Obstacle colours, cycled.
pub const OBSTACLE_COLORS: [RGBColor; 4] =
    [RGBColor(148, 103, 189), RGBColor(140, 86, 75), RGBColor(227, 119, 194), RGBColor(127, 127, 127)];
/// Joint colours, cycled.
pub const JOINT_COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];
/// The campaign maps' category colours: agreement and what ran (green), disagreement and
/// contact (red), not run (grey), a false alarm or no plan (orange), clear (blue), a missed
/// contact (purple).
pub const GREEN: RGBColor = RGBColor(44, 160, 44);
/// See [`GREEN`].
pub const RED: RGBColor = RGBColor(214, 39, 40);
/// See [`GREEN`].
pub const GREY: RGBColor = RGBColor(150, 150, 150);
/// See [`GREEN`].
pub const ORANGE: RGBColor = RGBColor(255, 127, 14);
/// See [`GREEN`].
pub const BLUE: RGBColor = RGBColor(31, 119, 180);
/// See [`GREEN`].
pub const PURPLE: RGBColor = RGBColor(117, 40, 160);
