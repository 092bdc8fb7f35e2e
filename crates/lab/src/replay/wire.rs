//! The replay's JSON layout ([`super::FORMAT`]): frames stored column by column as
//! delta-encoded integers packed into text, so that a long run stays a few MB and the page
//! parses it quickly.
//!
//! Every per-frame quantity is a *stream* of integers in frame-major order (frame 0's
//! values, then frame 1's, …): times in µs; box and robot poses as `x_mm, y_mm,
//! heading_mrad`; rope nodes as `x_mm, y_mm`; segment tensions in 0.1 N. Each value is
//! stored as its difference from the same quantity in the previous frame (the first frame
//! from 0), zigzag-mapped to a non-negative integer (0, −1, 1, −2, … → 0, 1, 2, 3, …) and
//! written as a little-endian variable-length number in the URL-safe base-64 alphabet
//! (`A–Z a–z 0–9 - _`): each character carries five bits, and its sixth bit (value 32) says
//! that more characters follow. A rope node that moves less than 16 mm between frames
//! takes one character per coordinate.
//!
//! State labels are stored as runs: a table of the distinct labels and, per robot, the
//! frames where its label changes. The page's decoder is `decodeFrames` in `viewer.js`;
//! [`Wire`] converts both ways in Rust.

use super::{BoxShape, Event, Frame, QPose, Replay, RobotShape, Units};
use serde::{Deserialize, Serialize};

/// The name of the frame encoding, written into [`WireFrames::encoding`].
pub const ENCODING: &str = "delta-zigzag-varint-b64";

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// Appends `v` to `out` in the stream encoding (zigzag, then five bits a character).
pub fn push_varint(out: &mut String, v: i64) {
    let mut z = ((v << 1) ^ (v >> 63)) as u64;
    loop {
        let low = (z & 31) as usize;
        z >>= 5;
        if z == 0 {
            out.push(ALPHABET[low] as char);
            return;
        }
        out.push(ALPHABET[low | 32] as char);
    }
}

/// The value of one alphabet character, or `None` for any other byte.
fn digit(c: u8) -> Option<u64> {
    Some(match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'-' => 62,
        b'_' => 63,
        _ => return None,
    } as u64)
}

/// Decodes a whole stream into integers; `Err` names the problem (a character outside the
/// alphabet, a number cut off or longer than 64 bits).
pub fn decode_stream(s: &str) -> Result<Vec<i64>, String> {
    let mut out = Vec::new();
    let (mut z, mut shift) = (0u64, 0u32);
    for (i, c) in s.bytes().enumerate() {
        let d = digit(c).ok_or_else(|| format!("character {i} ({c:#04x}) is not base-64"))?;
        if shift >= 64 || (shift > 59 && (d & 31) >> (64 - shift) != 0) {
            return Err(format!(
                "the number ending at character {i} exceeds 64 bits"
            ));
        }
        z |= (d & 31) << shift;
        if d & 32 == 0 {
            out.push((z >> 1) as i64 ^ -((z & 1) as i64));
            z = 0;
            shift = 0;
        } else {
            shift += 5;
        }
    }
    if shift != 0 {
        return Err("the stream ends inside a number".into());
    }
    Ok(out)
}

/// Delta-encodes `frames × width` values (frame-major) given by `value(frame, k)`.
fn encode_columns(frames: usize, width: usize, value: impl Fn(usize, usize) -> i64) -> String {
    let mut out = String::with_capacity(frames * width * 2);
    let mut prev = vec![0i64; width];
    for f in 0..frames {
        for (k, p) in prev.iter_mut().enumerate() {
            let v = value(f, k);
            push_varint(&mut out, v - *p);
            *p = v;
        }
    }
    out
}

/// Decodes a stream of `frames × width` deltas back into absolute values, frame-major.
fn decode_columns(s: &str, frames: usize, width: usize, what: &str) -> Result<Vec<i64>, String> {
    let mut v = decode_stream(s).map_err(|e| format!("frames.{what}: {e}"))?;
    if v.len() != frames * width {
        return Err(format!(
            "frames.{what} holds {} values, {frames} frames × {width} need {}",
            v.len(),
            frames * width
        ));
    }
    for i in width..v.len() {
        v[i] = v[i]
            .checked_add(v[i - width])
            .ok_or_else(|| format!("frames.{what}: a value overflows"))?;
    }
    Ok(v)
}

/// Each robot's state labels as runs: the label table and, per robot, `[first frame,
/// label index]` pairs in frame order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WireStates {
    /// The distinct labels, in order of first appearance.
    pub labels: Vec<String>,
    /// Per robot: `[frame, label]` where its label changes (the first at frame 0).
    pub runs: Vec<Vec<[u32; 2]>>,
}

/// The frames, column by column (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WireFrames {
    /// Always [`ENCODING`].
    pub encoding: String,
    /// Number of frames.
    pub count: usize,
    /// Frame times, µs.
    pub time_us: String,
    /// Box poses: `x_mm, y_mm, heading_mrad` per box.
    pub boxes: String,
    /// Robot poses: `x_mm, y_mm, heading_mrad` per robot.
    pub robots: String,
    /// Rope nodes: `x_mm, y_mm` per node, ropes one after the other.
    pub rope: String,
    /// Segment tensions, 0.1 N, ropes one after the other.
    pub tension: String,
    /// Robot state labels.
    pub states: WireStates,
}

/// The JSON object embedded in the page: [`Replay`] with its frames in [`WireFrames`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wire {
    /// See [`Replay::format`].
    pub format: String,
    /// See [`Replay::units`].
    pub units: Units,
    /// See [`Replay::title`].
    pub title: String,
    /// See [`Replay::frame_dt_s`].
    pub frame_dt_s: f64,
    /// See [`Replay::tension_scale_n`].
    #[serde(default)]
    pub tension_scale_n: Option<f64>,
    /// See [`Replay::boxes`].
    pub boxes: Vec<BoxShape>,
    /// See [`Replay::robots`].
    pub robots: Vec<RobotShape>,
    /// See [`Replay::rope_segments`].
    pub rope_segments: Vec<usize>,
    /// The frames.
    pub frames: WireFrames,
    /// See [`Replay::events`].
    pub events: Vec<Event>,
}

impl From<&Replay> for Wire {
    fn from(r: &Replay) -> Self {
        let n = r.frames.len();
        let f = &r.frames;
        let pose = |p: &QPose, k: usize| match k % 3 {
            0 => p.x_mm as i64,
            1 => p.y_mm as i64,
            _ => p.heading_mrad as i64,
        };
        let nb = f.first().map_or(0, |f| f.boxes.len());
        let nr = f.first().map_or(0, |f| f.robots.len());
        let nn = f.first().map_or(0, |f| f.rope_mm.len());
        let ns = f.first().map_or(0, |f| f.tension_dn.len());
        let mut labels: Vec<String> = Vec::new();
        let mut runs = vec![Vec::new(); nr];
        for (i, frame) in f.iter().enumerate() {
            for (k, s) in frame.states.iter().enumerate() {
                let last = runs[k].last().map(|r: &[u32; 2]| r[1] as usize);
                if last.is_some_and(|l| labels[l] == *s) {
                    continue;
                }
                let idx = match labels.iter().position(|l| l == s) {
                    Some(i) => i,
                    None => {
                        labels.push(s.clone());
                        labels.len() - 1
                    }
                };
                runs[k].push([i as u32, idx as u32]);
            }
        }
        Wire {
            format: r.format.clone(),
            units: r.units.clone(),
            title: r.title.clone(),
            frame_dt_s: r.frame_dt_s,
            tension_scale_n: r.tension_scale_n,
            boxes: r.boxes.clone(),
            robots: r.robots.clone(),
            rope_segments: r.rope_segments.clone(),
            frames: WireFrames {
                encoding: ENCODING.into(),
                count: n,
                time_us: encode_columns(n, 1, |i, _| (f[i].time_s * 1e6).round() as i64),
                boxes: encode_columns(n, 3 * nb, |i, k| pose(&f[i].boxes[k / 3], k)),
                robots: encode_columns(n, 3 * nr, |i, k| pose(&f[i].robots[k / 3], k)),
                rope: encode_columns(n, nn, |i, k| f[i].rope_mm[k] as i64),
                tension: encode_columns(n, ns, |i, k| f[i].tension_dn[k] as i64),
                states: WireStates { labels, runs },
            },
            events: r.events.clone(),
        }
    }
}

impl TryFrom<Wire> for Replay {
    type Error = String;

    /// Decodes the frames; `Err` names the stream or field that does not fit the scene.
    fn try_from(w: Wire) -> Result<Self, String> {
        let fr = &w.frames;
        if fr.encoding != ENCODING {
            return Err(format!(
                "frames.encoding is {:?}, this build reads {ENCODING:?}",
                fr.encoding
            ));
        }
        let n = fr.count;
        let (nb, nr) = (w.boxes.len(), w.robots.len());
        let nodes: usize = w.rope_segments.iter().map(|s| s + 1).sum();
        let segments: usize = w.rope_segments.iter().sum();
        let small = |v: i64, what: &str| {
            i32::try_from(v).map_err(|_| format!("frames.{what}: {v} is out of range"))
        };
        let times = decode_columns(&fr.time_us, n, 1, "time_us")?;
        let boxes = decode_columns(&fr.boxes, n, 3 * nb, "boxes")?;
        let robots = decode_columns(&fr.robots, n, 3 * nr, "robots")?;
        let rope = decode_columns(&fr.rope, n, 2 * nodes, "rope")?;
        let tension = decode_columns(&fr.tension, n, segments, "tension")?;
        if fr.states.runs.len() != nr {
            return Err(format!(
                "frames.states has runs for {} robots, the scene has {nr}",
                fr.states.runs.len()
            ));
        }
        let mut states: Vec<Vec<String>> = vec![Vec::with_capacity(nr); n];
        for (k, runs) in fr.states.runs.iter().enumerate() {
            if n > 0 && runs.first().map(|r| r[0]) != Some(0) {
                return Err(format!(
                    "frames.states: robot {} has no label at frame 0",
                    k + 1
                ));
            }
            for (j, &[start, label]) in runs.iter().enumerate() {
                let end = runs.get(j + 1).map_or(n, |r| r[0] as usize);
                let text =
                    fr.states.labels.get(label as usize).ok_or_else(|| {
                        format!("frames.states: label {label} is not in the table")
                    })?;
                if start as usize >= end || end > n {
                    return Err(format!(
                        "frames.states: robot {}'s runs are not increasing frames",
                        k + 1
                    ));
                }
                for s in &mut states[start as usize..end] {
                    s.push(text.clone());
                }
            }
        }
        let mut frames = Vec::with_capacity(n);
        for (i, st) in states.into_iter().enumerate() {
            let poses = |v: &[i64], what: &str| -> Result<Vec<QPose>, String> {
                v.chunks(3)
                    .map(|c| {
                        Ok(QPose::from([
                            small(c[0], what)?,
                            small(c[1], what)?,
                            small(c[2], what)?,
                        ]))
                    })
                    .collect()
            };
            frames.push(Frame {
                time_s: times[i] as f64 / 1e6,
                boxes: poses(&boxes[i * 3 * nb..(i + 1) * 3 * nb], "boxes")?,
                robots: poses(&robots[i * 3 * nr..(i + 1) * 3 * nr], "robots")?,
                states: st,
                rope_mm: rope[i * 2 * nodes..(i + 1) * 2 * nodes]
                    .iter()
                    .map(|&v| small(v, "rope"))
                    .collect::<Result<_, _>>()?,
                tension_dn: tension[i * segments..(i + 1) * segments]
                    .iter()
                    .map(|&v| small(v, "tension"))
                    .collect::<Result<_, _>>()?,
            });
        }
        Ok(Replay {
            format: w.format,
            units: w.units,
            title: w.title,
            frame_dt_s: w.frame_dt_s,
            tension_scale_n: w.tension_scale_n,
            boxes: w.boxes,
            robots: w.robots,
            rope_segments: w.rope_segments,
            frames,
            events: w.events,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn varints_round_trip() {
        let values = [
            0,
            1,
            -1,
            15,
            -16,
            16,
            -17,
            1000,
            -123_456_789,
            i32::MAX as i64,
            i32::MIN as i64,
            i64::MAX,
            i64::MIN,
        ];
        let mut s = String::new();
        for &v in &values {
            push_varint(&mut s, v);
        }
        assert_eq!(decode_stream(&s).unwrap(), values);
        // Small deltas take one character each.
        let mut one = String::new();
        for v in -16..16 {
            push_varint(&mut one, v);
        }
        assert_eq!(one.len(), 32);
    }

    #[test]
    fn bad_streams_are_errors() {
        assert!(decode_stream("A!").unwrap_err().contains("not base-64"));
        assert!(decode_stream("g").unwrap_err().contains("ends inside"));
        assert!(decode_stream(&"_".repeat(14))
            .unwrap_err()
            .contains("64 bits"));
    }
}
