//! Parsed view of the 40-byte `wirelessRemote` block (§6): the Unitree handheld remote.

use super::wire::{get, put};

/// Button bits as a little-endian u16 at byte 2 (GCC bit-field order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Buttons(pub u16);

impl Buttons {
    pub const R1: u16 = 1 << 0;
    pub const L1: u16 = 1 << 1;
    pub const START: u16 = 1 << 2;
    pub const SELECT: u16 = 1 << 3;
    pub const R2: u16 = 1 << 4;
    pub const L2: u16 = 1 << 5;
    pub const F1: u16 = 1 << 6;
    pub const F2: u16 = 1 << 7;
    pub const A: u16 = 1 << 8;
    pub const B: u16 = 1 << 9;
    pub const X: u16 = 1 << 10;
    pub const Y: u16 = 1 << 11;
    pub const UP: u16 = 1 << 12;
    pub const RIGHT: u16 = 1 << 13;
    pub const DOWN: u16 = 1 << 14;
    pub const LEFT: u16 = 1 << 15;

    /// True if every bit of `mask` is pressed (so chords like L2+A work).
    pub const fn pressed(self, mask: u16) -> bool {
        self.0 & mask == mask
    }
    pub const fn l1(self) -> bool {
        self.pressed(Self::L1)
    }
    pub const fn l2(self) -> bool {
        self.pressed(Self::L2)
    }
    pub const fn r1(self) -> bool {
        self.pressed(Self::R1)
    }
    pub const fn r2(self) -> bool {
        self.pressed(Self::R2)
    }
    pub const fn a(self) -> bool {
        self.pressed(Self::A)
    }
    pub const fn b(self) -> bool {
        self.pressed(Self::B)
    }
    pub const fn x(self) -> bool {
        self.pressed(Self::X)
    }
    pub const fn y(self) -> bool {
        self.pressed(Self::Y)
    }
    pub const fn start(self) -> bool {
        self.pressed(Self::START)
    }
    pub const fn select(self) -> bool {
        self.pressed(Self::SELECT)
    }
}

const HEAD: usize = 0;
const BUTTONS: usize = 2;
const LX: usize = 4;
const RX: usize = 8;
const RY: usize = 12;
const L2: usize = 16;
const LY: usize = 20;

/// Remote state. Stick values are raw floats from the wire and may be non-finite.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Remote {
    pub head: [u8; 2],
    pub buttons: Buttons,
    pub lx: f32,
    pub rx: f32,
    pub ry: f32,
    /// Analog L2 trigger.
    pub l2: f32,
    pub ly: f32,
}

impl Remote {
    pub fn parse(raw: &[u8; 40]) -> Self {
        Remote {
            head: get(raw, HEAD),
            buttons: Buttons(get(raw, BUTTONS)),
            lx: get(raw, LX),
            rx: get(raw, RX),
            ry: get(raw, RY),
            l2: get(raw, L2),
            ly: get(raw, LY),
        }
    }

    /// Inverse of [`Remote::parse`]; the 16 idle bytes are zero.
    pub fn to_bytes(&self) -> [u8; 40] {
        let mut raw = [0u8; 40];
        put(&mut raw, HEAD, self.head);
        put(&mut raw, BUTTONS, self.buttons.0);
        put(&mut raw, LX, self.lx);
        put(&mut raw, RX, self.rx);
        put(&mut raw, RY, self.ry);
        put(&mut raw, L2, self.l2);
        put(&mut raw, LY, self.ly);
        raw
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_positions_of_buttons_and_sticks() {
        let mut raw = [0u8; 40];
        raw[2] = 0b0000_0010; // L1
        raw[3] = 0b0000_0001; // A
        raw[4..8].copy_from_slice(&0.5f32.to_le_bytes()); // lx
        raw[20..24].copy_from_slice(&(-1.0f32).to_le_bytes()); // ly
        let r = Remote::parse(&raw);
        assert!(r.buttons.l1() && r.buttons.a());
        assert!(!r.buttons.r1() && !r.buttons.l2() && !r.buttons.b());
        assert!(r.buttons.pressed(Buttons::L1 | Buttons::A));
        assert_eq!((r.lx, r.ly, r.rx), (0.5, -1.0, 0.0));
        assert_eq!(r.to_bytes(), raw);
    }

    #[test]
    fn each_named_button_has_its_bit() {
        type Getter = fn(Buttons) -> bool;
        let cases: [(u16, Getter); 10] = [
            (Buttons::R1, Buttons::r1),
            (Buttons::L1, Buttons::l1),
            (Buttons::START, Buttons::start),
            (Buttons::SELECT, Buttons::select),
            (Buttons::R2, Buttons::r2),
            (Buttons::L2, Buttons::l2),
            (Buttons::A, Buttons::a),
            (Buttons::B, Buttons::b),
            (Buttons::X, Buttons::x),
            (Buttons::Y, Buttons::y),
        ];
        for (i, (mask, f)) in cases.iter().enumerate() {
            assert!(f(Buttons(*mask)));
            for (j, (other, _)) in cases.iter().enumerate() {
                if i != j {
                    assert!(!f(Buttons(*other)));
                }
            }
        }
        // Byte 2 bit 4 is R2, byte 3 bit 3 is Y (§6).
        assert!(Remote::parse(&{
            let mut r = [0u8; 40];
            r[2] = 1 << 4;
            r[3] = 1 << 3;
            r
        })
        .buttons
        .pressed(Buttons::R2 | Buttons::Y));
    }
}
