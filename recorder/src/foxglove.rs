//! The Foxglove view of our messages: JSON messages (message encoding `json`) with JSON-schema
//! schemas named after the Foxglove types (`foxglove.RawImage`, `foxglove.Grid`, ...), which the
//! Foxglove app decodes and renders without any extension. Byte fields are base64 strings marked
//! `contentEncoding: base64` in the schema, as Foxglove's JSON decoding expects.
//!
//! Frames of reference: `world` (x east, y north, z up), `base_link` (the robot, from
//! `robot/state`), `camera` (optical convention: x right, y down, z forward, from each frame's
//! camera pose).

use base64::Engine;
use serde_json::{json, Value};

use mfnp_shared::category;
use mfnp_shared::msg::{
    CameraFrame, EventKind, FrameHeader, MapHeader, MapSummary, NavCmd, NavGoal, PolicyEvent,
    RobotState, CH_EXPLORED, CH_FIRST_OBJECT, CH_OBSTACLE, CH_PAST,
};
use mfnp_shared::pose::CameraPose;

pub const JSON: &str = "json";
pub const JSON_SCHEMA: &str = "jsonschema";

fn b64(data: &[u8]) -> String {
    base64::engine::general_purpose::STANDARD.encode(data)
}

pub fn time(ns: u64) -> Value {
    json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

/// Quaternion (x, y, z, w) of a rotation matrix given by its columns.
fn quat_from_columns(c: [[f32; 3]; 3]) -> [f64; 4] {
    let m = |r: usize, k: usize| c[k][r] as f64;
    let t = m(0, 0) + m(1, 1) + m(2, 2);
    let q = if t > 0.0 {
        let s = (t + 1.0).sqrt() * 2.0;
        [
            (m(2, 1) - m(1, 2)) / s,
            (m(0, 2) - m(2, 0)) / s,
            (m(1, 0) - m(0, 1)) / s,
            0.25 * s,
        ]
    } else if m(0, 0) > m(1, 1) && m(0, 0) > m(2, 2) {
        let s = (1.0 + m(0, 0) - m(1, 1) - m(2, 2)).sqrt() * 2.0;
        [
            0.25 * s,
            (m(0, 1) + m(1, 0)) / s,
            (m(0, 2) + m(2, 0)) / s,
            (m(2, 1) - m(1, 2)) / s,
        ]
    } else if m(1, 1) > m(2, 2) {
        let s = (1.0 + m(1, 1) - m(0, 0) - m(2, 2)).sqrt() * 2.0;
        [
            (m(0, 1) + m(1, 0)) / s,
            0.25 * s,
            (m(1, 2) + m(2, 1)) / s,
            (m(0, 2) - m(2, 0)) / s,
        ]
    } else {
        let s = (1.0 + m(2, 2) - m(0, 0) - m(1, 1)).sqrt() * 2.0;
        [
            (m(0, 2) + m(2, 0)) / s,
            (m(1, 2) + m(2, 1)) / s,
            0.25 * s,
            (m(1, 0) - m(0, 1)) / s,
        ]
    };
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-12);
    [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
}

/// Quaternion of roll, pitch, yaw (applied in the order yaw, pitch, roll: Z-Y-X).
pub fn quat_rpy(roll: f32, pitch: f32, yaw: f32) -> [f64; 4] {
    let (sr, cr) = (roll as f64 * 0.5).sin_cos();
    let (sp, cp) = (pitch as f64 * 0.5).sin_cos();
    let (sy, cy) = (yaw as f64 * 0.5).sin_cos();
    [
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ]
}

/// Orientation of the optical camera frame in the world.
pub fn camera_quat(pose: &CameraPose) -> [f64; 4] {
    quat_from_columns([
        pose.rotate_to_world([1.0, 0.0, 0.0]),
        pose.rotate_to_world([0.0, 1.0, 0.0]),
        pose.rotate_to_world([0.0, 0.0, 1.0]),
    ])
}

fn vec3(x: f32, y: f32, z: f32) -> Value {
    json!({ "x": x, "y": y, "z": z })
}

fn quat(q: [f64; 4]) -> Value {
    json!({ "x": q[0], "y": q[1], "z": q[2], "w": q[3] })
}

// ---- schemas -----------------------------------------------------------------------------------

fn obj(props: Value) -> Value {
    json!({ "type": "object", "properties": props })
}

fn time_schema() -> Value {
    obj(json!({ "sec": { "type": "integer" }, "nsec": { "type": "integer" } }))
}

fn vec3_schema() -> Value {
    obj(json!({ "x": { "type": "number" }, "y": { "type": "number" }, "z": { "type": "number" } }))
}

fn quat_schema() -> Value {
    obj(json!({
        "x": { "type": "number" }, "y": { "type": "number" },
        "z": { "type": "number" }, "w": { "type": "number" }
    }))
}

fn pose_schema() -> Value {
    obj(json!({ "position": vec3_schema(), "orientation": quat_schema() }))
}

fn bytes_schema() -> Value {
    json!({ "type": "string", "contentEncoding": "base64" })
}

fn numbers(n: usize) -> Value {
    json!({ "type": "array", "items": { "type": "number" }, "minItems": n, "maxItems": n })
}

/// The JSON schema of a Foxglove type (only the fields we write), or of one of our own JSON views.
pub fn schema(name: &str) -> Vec<u8> {
    let s = match name {
        "foxglove.RawImage" => obj(json!({
            "timestamp": time_schema(), "frame_id": { "type": "string" },
            "width": { "type": "integer" }, "height": { "type": "integer" },
            "encoding": { "type": "string" }, "step": { "type": "integer" },
            "data": bytes_schema()
        })),
        "foxglove.CameraCalibration" => obj(json!({
            "timestamp": time_schema(), "frame_id": { "type": "string" },
            "width": { "type": "integer" }, "height": { "type": "integer" },
            "distortion_model": { "type": "string" },
            "D": { "type": "array", "items": { "type": "number" } },
            "K": numbers(9), "R": numbers(9), "P": numbers(12)
        })),
        "foxglove.PoseInFrame" => obj(json!({
            "timestamp": time_schema(), "frame_id": { "type": "string" }, "pose": pose_schema()
        })),
        "foxglove.FrameTransform" => obj(json!({
            "timestamp": time_schema(), "parent_frame_id": { "type": "string" },
            "child_frame_id": { "type": "string" },
            "translation": vec3_schema(), "rotation": quat_schema()
        })),
        "foxglove.Grid" => obj(json!({
            "timestamp": time_schema(), "frame_id": { "type": "string" }, "pose": pose_schema(),
            "column_count": { "type": "integer" },
            "cell_size": obj(json!({ "x": { "type": "number" }, "y": { "type": "number" } })),
            "row_stride": { "type": "integer" }, "cell_stride": { "type": "integer" },
            "fields": { "type": "array", "items": obj(json!({
                "name": { "type": "string" }, "offset": { "type": "integer" },
                "type": { "type": "integer" }
            })) },
            "data": bytes_schema()
        })),
        "foxglove.Log" => obj(json!({
            "timestamp": time_schema(), "level": { "type": "integer" },
            "message": { "type": "string" }, "name": { "type": "string" },
            "file": { "type": "string" }, "line": { "type": "integer" }
        })),
        other => json!({ "type": "object", "title": other,
            "description": "JSON view of the message of the same name in docs/contract.md" }),
    };
    serde_json::to_vec(&s).unwrap_or_default()
}

// ---- messages ----------------------------------------------------------------------------------

pub fn raw_image(frame: &CameraFrame) -> Value {
    let h = &frame.header;
    let n = frame.pixels();
    json!({
        "timestamp": time(h.stamp_ns), "frame_id": "camera",
        "width": h.width, "height": h.height, "encoding": "rgb8", "step": h.width * 3,
        "data": b64(&frame.rgb[..3 * n])
    })
}

pub fn depth_image(frame: &CameraFrame) -> Value {
    let h = &frame.header;
    let n = frame.pixels();
    let mut bytes = Vec::with_capacity(4 * n);
    for d in &frame.depth[..n] {
        bytes.extend_from_slice(&d.to_le_bytes());
    }
    json!({
        "timestamp": time(h.stamp_ns), "frame_id": "camera",
        "width": h.width, "height": h.height, "encoding": "32FC1", "step": h.width * 4,
        "data": b64(&bytes)
    })
}

pub fn calibration(h: &FrameHeader) -> Value {
    let f = (h.width as f64 * 0.5) / (h.hfov_rad as f64 * 0.5).tan();
    let (cx, cy) = (h.width as f64 * 0.5, h.height as f64 * 0.5);
    json!({
        "timestamp": time(h.stamp_ns), "frame_id": "camera",
        "width": h.width, "height": h.height, "distortion_model": "", "D": [],
        "K": [f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0],
        "R": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        "P": [f, 0.0, cx, 0.0, 0.0, f, cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    })
}

pub fn camera_transform(h: &FrameHeader) -> Value {
    let p = CameraPose::from(h.pose);
    json!({
        "timestamp": time(h.stamp_ns), "parent_frame_id": "world", "child_frame_id": "camera",
        "translation": vec3(p.x, p.y, p.z), "rotation": quat(camera_quat(&p))
    })
}

pub fn robot_pose(s: &RobotState) -> Value {
    let p = &s.pose;
    json!({
        "timestamp": time(s.stamp_ns), "frame_id": "world",
        "pose": { "position": vec3(p.x, p.y, p.z), "orientation": quat(quat_rpy(p.roll, p.pitch, p.yaw)) }
    })
}

pub fn robot_transform(s: &RobotState) -> Value {
    let p = &s.pose;
    json!({
        "timestamp": time(s.stamp_ns), "parent_frame_id": "world", "child_frame_id": "base_link",
        "translation": vec3(p.x, p.y, p.z), "rotation": quat(quat_rpy(p.roll, p.pitch, p.yaw))
    })
}

pub fn robot_state_json(s: &RobotState) -> Value {
    json!({
        "seq": s.seq, "stamp_ns": s.stamp_ns,
        "pose": { "x": s.pose.x, "y": s.pose.y, "z": s.pose.z,
                  "roll": s.pose.roll, "pitch": s.pose.pitch, "yaw": s.pose.yaw },
        "vx": s.vx, "vy": s.vy, "yaw_rate": s.yaw_rate, "quaternion": s.quaternion,
        "gyro": s.gyro, "accel": s.accel, "foot_force": s.foot_force, "mode": s.mode,
        "gait": s.gait, "battery_soc": s.battery_soc, "link": s.link, "on_stairs": s.on_stairs,
        "state_age_ns": s.state_age_ns
    })
}

fn episode(e: &mfnp_shared::msg::EpisodeStep) -> Value {
    json!({ "episode_id": e.episode_id, "step": e.step, "frame_seq": e.frame_seq,
            "target_category": e.target_category })
}

pub fn summary_json(s: &MapSummary) -> Value {
    let cats: serde_json::Map<String, Value> = s
        .category_cells
        .iter()
        .enumerate()
        .filter(|(_, &n)| n > 0)
        .map(|(id, &n)| (category::name(id as u8).to_string(), json!(n)))
        .collect();
    json!({
        "seq": s.seq, "stamp_ns": s.stamp_ns, "episode": episode(&s.episode), "floor": s.floor,
        "num_floors": s.num_floors, "explored_m2": s.explored_m2,
        "explored_growth": s.explored_growth, "growth_window": s.growth_window,
        "category_cells": cats, "stairs_cells": s.stairs_cells,
        "stairs_x": s.stairs_x, "stairs_y": s.stairs_y
    })
}

pub fn goal_json(g: &NavGoal) -> Value {
    json!({
        "seq": g.seq, "stamp_ns": g.stamp_ns, "episode": episode(&g.episode), "kind": g.kind,
        "stop_at_goal": g.stop_at_goal, "camera_tilt": g.camera_tilt, "floor": g.floor,
        "x": g.x, "y": g.y,
        "radius_m": g.radius_m, "block_x": g.block_x, "block_y": g.block_y,
        "block_radius_m": g.block_radius_m, "epoch": g.epoch
    })
}

/// The goal as a pose (drawn as an arrow in the 3D panel) at height `z`.
pub fn goal_pose(g: &NavGoal, z: f32) -> Value {
    json!({
        "timestamp": time(g.stamp_ns), "frame_id": "world",
        "pose": { "position": vec3(g.x, g.y, z), "orientation": quat([0.0, 0.0, 0.0, 1.0]) }
    })
}

pub fn cmd_json(c: &NavCmd) -> Value {
    json!({
        "seq": c.seq, "stamp_ns": c.stamp_ns, "valid_until_ns": c.valid_until_ns,
        "episode": episode(&c.episode), "kind": c.kind, "action": c.action, "gait": c.gait,
        "vx": c.vx, "vy": c.vy, "yaw_rate": c.yaw_rate
    })
}

fn event_name(kind: u16) -> String {
    EventKind::from_u16(kind).map_or(format!("kind{kind}"), |k| format!("{k:?}"))
}

pub fn event_json(e: &PolicyEvent) -> Value {
    json!({
        "seq": e.seq, "stamp_ns": e.stamp_ns, "episode": episode(&e.episode),
        "kind": e.kind, "kind_name": event_name(e.kind), "floor": e.floor,
        "values": e.values, "text": e.text.as_str()
    })
}

/// A policy event as a line in Foxglove's Log panel.
pub fn event_log(e: &PolicyEvent) -> Value {
    use EventKind::*;
    let level = match EventKind::from_u16(e.kind) {
        Some(Stuck | LlmFailure | Deadman | LinkLost | TargetRejected | TargetAbandoned) => 3,
        _ => 2,
    };
    let vals: Vec<String> = e
        .values
        .iter()
        .filter(|v| **v != 0.0)
        .map(|v| format!("{v:.3}"))
        .collect();
    json!({
        "timestamp": time(e.stamp_ns), "level": level,
        "message": format!("{} floor {} step {}: {} [{}]", event_name(e.kind), e.floor,
            e.episode.step, e.text.as_str(), vals.join(", ")),
        "name": "policy", "file": "", "line": 0
    })
}

/// A map as a Foxglove grid of 4-byte cells: obstacle, explored, visited (current or past
/// position) and the category id of the strongest object (or stairs) channel, 0 if none.
pub fn grid(h: &MapHeader, cells: &[u8]) -> Value {
    let plane = h.plane();
    let chans = h.channels as usize;
    let ch = |c: usize| &cells[c * plane..(c + 1) * plane];
    let mut data = vec![0u8; plane * 4];
    if chans > CH_PAST && cells.len() >= chans * plane {
        let (obst, expl, cur, past) = (
            ch(CH_OBSTACLE),
            ch(CH_EXPLORED),
            ch(mfnp_shared::msg::CH_CURRENT),
            ch(CH_PAST),
        );
        let mut best = vec![0u8; plane];
        for c in CH_FIRST_OBJECT..chans {
            let id = h.channel_ids.get(c).copied().unwrap_or(0);
            // class channels only: the tagged ones (stair height, object frames) are no label
            if id >= mfnp_shared::msg::CH_TAG_STAIR_HEIGHT {
                continue;
            }
            for (i, &v) in ch(c).iter().enumerate() {
                if v > best[i] {
                    best[i] = v;
                    data[4 * i + 3] = id;
                }
            }
        }
        for i in 0..plane {
            data[4 * i] = obst[i];
            data[4 * i + 1] = expl[i];
            data[4 * i + 2] = cur[i].max(past[i]);
        }
    }
    let field = |name: &str, offset: u32| json!({ "name": name, "offset": offset, "type": 1 });
    json!({
        "timestamp": time(h.stamp_ns), "frame_id": "world",
        "pose": { "position": vec3(h.origin_x, h.origin_y, h.floor_z),
                  "orientation": quat([0.0, 0.0, 0.0, 1.0]) },
        "column_count": h.cols,
        "cell_size": { "x": h.resolution_m, "y": h.resolution_m },
        "row_stride": h.cols * 4, "cell_stride": 4,
        "fields": [field("obstacle", 0), field("explored", 1), field("visited", 2), field("object", 3)],
        "data": b64(&data)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
        let [x, y, z, w] = q;
        // v' = q v q*, expanded.
        let t = [
            2.0 * (y * v[2] - z * v[1]),
            2.0 * (z * v[0] - x * v[2]),
            2.0 * (x * v[1] - y * v[0]),
        ];
        [
            v[0] + w * t[0] + (y * t[2] - z * t[1]),
            v[1] + w * t[1] + (z * t[0] - x * t[2]),
            v[2] + w * t[2] + (x * t[1] - y * t[0]),
        ]
    }

    #[test]
    fn camera_quaternion_matches_the_pose_model() {
        let p = CameraPose {
            x: 0.0,
            y: 0.0,
            z: 0.9,
            yaw: 0.7,
            pitch: -0.3,
        };
        let q = camera_quat(&p);
        for axis in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] {
            let want = p.rotate_to_world([axis[0] as f32, axis[1] as f32, axis[2] as f32]);
            let got = rotate(q, axis);
            for k in 0..3 {
                assert!(
                    (got[k] - want[k] as f64).abs() < 1e-5,
                    "{axis:?}: {got:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn yaw_quaternion_turns_x_towards_y() {
        let q = quat_rpy(0.0, 0.0, std::f32::consts::FRAC_PI_2);
        let v = rotate(q, [1.0, 0.0, 0.0]);
        assert!((v[1] - 1.0).abs() < 1e-6 && v[0].abs() < 1e-6);
    }

    #[test]
    fn schemas_are_json_objects_with_base64_bytes() {
        for name in ["foxglove.RawImage", "foxglove.Grid"] {
            let v: Value = serde_json::from_slice(&schema(name)).unwrap();
            assert_eq!(v["properties"]["data"]["contentEncoding"], "base64");
        }
    }

    #[test]
    fn grid_takes_the_strongest_object() {
        let h = MapHeader {
            rows: 1,
            cols: 2,
            channels: 6,
            resolution_m: 0.05,
            channel_ids: {
                let mut ids = [0u8; 24];
                ids[4] = category::CHAIR;
                ids[5] = category::BED;
                ids
            },
            ..MapHeader::default()
        };
        // channel-major: obstacle, explored, current, past, chair, bed; two cells each
        let cells = [1, 0, 1, 1, 0, 0, 0, 1, 5, 2, 3, 9];
        let g = grid(&h, &cells);
        let data = base64::engine::general_purpose::STANDARD
            .decode(g["data"].as_str().unwrap())
            .unwrap();
        assert_eq!(data, vec![1, 1, 0, category::CHAIR, 0, 1, 1, category::BED]);
    }
}
