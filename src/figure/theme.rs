//! Themes: what each [`Ink`] role is in colour, and the dashes and marker
//! shapes that tell series apart where colour cannot (print).

use super::{Dash, Ink, Shape};

/// A colour scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Theme {
    /// Dark lines on white: screens and slides.
    Light,
    /// Light lines on a dark grey: dark slides.
    Dark,
    /// Black and greys on white, each series with its own dash and marker:
    /// distinguishable on a greyscale printer.
    Print,
}

impl Theme {
    /// Every theme, with the name `--theme` takes.
    pub const ALL: [(Theme, &'static str); 3] = [
        (Theme::Light, "light"),
        (Theme::Dark, "dark"),
        (Theme::Print, "print"),
    ];

    /// The background.
    pub(crate) fn background(self) -> Rgb {
        match self {
            Theme::Dark => Rgb(30, 32, 36),
            Theme::Light | Theme::Print => Rgb(255, 255, 255),
        }
    }

    /// The grid's lines: major, then minor.
    pub(crate) fn grid(self) -> (Rgb, Rgb) {
        match self {
            Theme::Dark => (Rgb(70, 72, 78), Rgb(50, 52, 57)),
            Theme::Light | Theme::Print => (Rgb(215, 215, 215), Rgb(238, 238, 238)),
        }
    }

    /// The colour of `ink`.
    pub(crate) fn colour(self, ink: Ink) -> Rgb {
        match (self, ink) {
            (Theme::Light, Ink::Series(i)) => LIGHT[i % LIGHT.len()],
            (Theme::Dark, Ink::Series(i)) => DARK[i % DARK.len()],
            // The dash changes with every series, the grey every fourth.
            (Theme::Print, Ink::Series(i)) => GREYS[(i / PRINT_DASHES.len()) % GREYS.len()],
            (Theme::Dark, Ink::Foreground) => Rgb(232, 232, 232),
            (_, Ink::Foreground) => Rgb(0, 0, 0),
            (Theme::Dark, Ink::Muted) => Rgb(150, 150, 150),
            (_, Ink::Muted) => Rgb(110, 110, 110),
            (Theme::Light, Ink::Unstable) => Rgb(244, 190, 186),
            (Theme::Light, Ink::Oscillating) => Rgb(178, 208, 236),
            (Theme::Light, Ink::Monotone) => Rgb(186, 228, 179),
            (Theme::Dark, Ink::Unstable) => Rgb(120, 52, 50),
            (Theme::Dark, Ink::Oscillating) => Rgb(44, 78, 118),
            (Theme::Dark, Ink::Monotone) => Rgb(48, 100, 52),
            // Three clearly separated grey levels.
            (Theme::Print, Ink::Unstable) => Rgb(120, 120, 120),
            (Theme::Print, Ink::Oscillating) => Rgb(200, 200, 200),
            (Theme::Print, Ink::Monotone) => Rgb(250, 250, 250),
            (Theme::Light, Ink::BandLight) => Rgb(232, 232, 232),
            (Theme::Light, Ink::BandAccent) => Rgb(206, 236, 200),
            (Theme::Dark, Ink::BandLight) => Rgb(55, 58, 64),
            (Theme::Dark, Ink::BandAccent) => Rgb(45, 80, 50),
            (Theme::Print, Ink::BandLight) => Rgb(235, 235, 235),
            (Theme::Print, Ink::BandAccent) => Rgb(210, 210, 210),
        }
    }

    /// The dash a stroke of `ink` asked as `dash` gets: in print, series
    /// drawn solid are told apart by a pattern of their own.
    pub(crate) fn dash(self, ink: Ink, dash: Dash) -> Dash {
        match (self, ink, dash) {
            (Theme::Print, Ink::Series(i), Dash::Solid) => PRINT_DASHES[i % PRINT_DASHES.len()],
            _ => dash,
        }
    }

    /// The marker shape a series marker asked as `shape` gets (print varies it).
    pub(crate) fn shape(self, ink: Ink, shape: Shape) -> Shape {
        match (self, ink, shape) {
            (Theme::Print, Ink::Series(i), Shape::Circle) => PRINT_SHAPES[i % PRINT_SHAPES.len()],
            _ => shape,
        }
    }
}

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// The colour `0xrrggbb`.
    const fn from_hex(hex: u32) -> Rgb {
        Rgb((hex >> 16) as u8, (hex >> 8) as u8, hex as u8)
    }

    /// `#rrggbb`.
    pub(crate) fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// The colours of the codes `0xrrggbb`, in order.
const fn palette<const N: usize>(hex: [u32; N]) -> [Rgb; N] {
    let mut colours = [Rgb(0, 0, 0); N];
    let mut i = 0;
    while i < N {
        colours[i] = Rgb::from_hex(hex[i]);
        i += 1;
    }
    colours
}

/// Tableau 10 and two more: well separated on white.
const LIGHT: [Rgb; 12] = palette([
    0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22,
    0x17becf, 0x000080, 0x800000,
]);

/// The same hues, lighter, for a dark background.
const DARK: [Rgb; 12] = palette([
    0x64aae6, 0xffa046, 0x64d264, 0xff6464, 0xbe96f0, 0xc89682, 0xfaa0dc, 0xbebebe, 0xdcdc50,
    0x50dceb, 0x8c8cff, 0xe67878,
]);

/// Black and two greys, each dark enough on paper.
const GREYS: [Rgb; 3] = [Rgb(0, 0, 0), Rgb(100, 100, 100), Rgb(150, 150, 150)];

/// The patterns series get in print, in order.
const PRINT_DASHES: [Dash; 4] = [Dash::Solid, Dash::Dashed, Dash::Dotted, Dash::DashDot];

/// The marker shapes series get in print, in order.
const PRINT_SHAPES: [Shape; 4] = [
    Shape::Circle,
    Shape::Square,
    Shape::Triangle,
    Shape::Diamond,
];
