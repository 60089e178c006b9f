//! The generators of the fuzz targets: OBJ and MTL statements with hostile
//! values, whole OBJ files around a well-formed body, byte mutations, and
//! hostile numbers for scene files.

use proptest::prelude::*;

pub fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-10.0f32..10.0).prop_map(|v| format!("{v}")),
        1 => Just("nan".to_owned()),
        1 => Just("-inf".to_owned()),
        1 => Just("1e39".to_owned()),
        1 => Just("0".to_owned()),
        1 => Just("-0.0".to_owned()),
        1 => Just("1e-45".to_owned()),
        1 => Just("3.4e38".to_owned()),
        1 => Just("x".to_owned()),
    ]
}

pub fn index() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (1i64..12).prop_map(|i| i.to_string()),
        1 => (-12i64..0).prop_map(|i| i.to_string()),
        1 => Just("0".to_owned()),
        1 => Just("99999999999999999999".to_owned()),
        1 => Just("4294967296".to_owned()),
    ]
}

pub fn corner() -> impl Strategy<Value = String> {
    (
        index(),
        proptest::option::of(index()),
        proptest::option::of(index()),
        0u8..5,
    )
        .prop_map(|(v, t, n, form)| match form {
            0 => v,
            1 => format!("{v}/{}", t.unwrap_or_default()),
            2 => format!("{v}//{}", n.unwrap_or_default()),
            3 => format!("{v}/{}/{}", t.unwrap_or_default(), n.unwrap_or_default()),
            _ => format!("{v}/{}/{}/1", t.unwrap_or_default(), n.unwrap_or_default()),
        })
}

/// File names as OBJ/MTL files write them, hostile ones included.
pub fn reference() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("m.mtl".to_owned()),
        Just("tex/t.png".to_owned()),
        Just("tex\\t.png".to_owned()),
        Just("t.png".to_owned()),
        Just("../outside.png".to_owned()),
        Just("../../../../etc/passwd".to_owned()),
        Just("/etc/shadow".to_owned()),
        Just("C:\\Windows\\win.ini".to_owned()),
        Just("\\\\server\\share\\x.png".to_owned()),
        Just("file:///etc/passwd".to_owned()),
        Just("/dev/zero".to_owned()),
        Just("model.obj".to_owned()),
        Just("tex".to_owned()),
        Just(".".to_owned()),
        Just("".to_owned()),
        "[a-z ]{0,12}\\.(png|mtl|jpg)",
    ]
}

pub fn texture_statement() -> impl Strategy<Value = String> {
    (
        prop_oneof![
            Just("map_Kd"),
            Just("map_Ks"),
            Just("map_Ns"),
            Just("map_Pr"),
            Just("map_Bump"),
            Just("bump"),
            Just("norm"),
            Just("map_d"),
        ],
        prop_oneof![
            Just(""),
            Just("-bm 0.5 "),
            Just("-s 1 1 1 "),
            Just("-clamp on "),
            Just("-o 1 "),
            Just("-mm 0 "),
            Just("-texres "),
            Just("-unknown value "),
        ],
        reference(),
    )
        .prop_map(|(key, flags, name)| format!("{key} {flags}{name}"))
}

pub fn obj_line() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => (number(), number(), number(), proptest::option::of(number()))
            .prop_map(|(x, y, z, w)| format!("v {x} {y} {z} {}", w.unwrap_or_default())),
        3 => (number(), number()).prop_map(|(u, v)| format!("vt {u} {v}")),
        3 => (number(), number(), number()).prop_map(|(x, y, z)| format!("vn {x} {y} {z}")),
        8 => proptest::collection::vec(corner(), 0..7).prop_map(|c| format!("f {}", c.join(" "))),
        1 => proptest::collection::vec(index(), 0..4).prop_map(|c| format!("l {}", c.join(" "))),
        1 => proptest::collection::vec(index(), 0..3).prop_map(|c| format!("p {}", c.join(" "))),
        1 => "[a-zA-Z0-9 é\u{1F600}]{0,10}".prop_map(|n| format!("o {n}")),
        1 => "[a-z]{0,6}".prop_map(|n| format!("g {n}")),
        2 => prop_oneof![Just("a"), Just("b"), Just(""), Just("missing")]
            .prop_map(|n| format!("usemtl {n}")),
        1 => reference().prop_map(|n| format!("mtllib {n}")),
        1 => Just("s off".to_owned()),
        1 => "[ -~]{0,40}",
        1 => proptest::collection::vec(any::<u8>(), 0..16)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
    ]
}

pub fn mtl_line() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => prop_oneof![Just("a"), Just("b"), Just(""), Just("a")]
            .prop_map(|n| format!("newmtl {n}")),
        2 => (
            prop_oneof![Just("Kd"), Just("Ks"), Just("Ka")],
            number(),
            number(),
            number()
        )
            .prop_map(|(k, r, g, b)| format!("{k} {r} {g} {b}")),
        3 => (
            prop_oneof![
                Just("Ns"),
                Just("Ni"),
                Just("d"),
                Just("Tr"),
                Just("Pr"),
                Just("aniso"),
                Just("anisor"),
                Just("illum")
            ],
            number()
        )
            .prop_map(|(k, v)| format!("{k} {v}")),
        3 => texture_statement(),
        1 => "[ -~]{0,30}",
    ]
}

/// Raw bytes of a generated file: lines, optionally a BOM, NULs and invalid UTF-8.
pub fn text_file(
    line: impl Strategy<Value = String>,
    max_lines: usize,
) -> impl Strategy<Value = Vec<u8>> {
    (
        proptest::collection::vec(line, 0..max_lines),
        any::<bool>(),
        proptest::collection::vec(
            (
                any::<prop::sample::Index>(),
                prop_oneof![Just(0u8), Just(0xFFu8), Just(0xC3u8)],
            ),
            0..3,
        ),
    )
        .prop_map(|(lines, bom, bad_bytes)| {
            let mut bytes = if bom {
                b"\xEF\xBB\xBF".to_vec()
            } else {
                Vec::new()
            };
            bytes.extend(lines.join("\n").into_bytes());
            for (at, byte) in bad_bytes {
                if !bytes.is_empty() {
                    let i = at.index(bytes.len());
                    bytes.insert(i, byte);
                }
            }
            bytes
        })
}

/// A well-formed OBJ body: `vertices` finite vertices (with UVs and
/// normals), faces of in-range corners in the four index forms, groups and
/// material switches. The hostile lines are added by [`obj_file`].
pub fn valid_obj_body() -> impl Strategy<Value = Vec<String>> {
    (3usize..12).prop_flat_map(|vertices| {
        let coordinate = -10.0f32..10.0;
        let in_range = 1..=vertices;
        (
            proptest::collection::vec(
                (coordinate.clone(), coordinate.clone(), coordinate),
                vertices,
            ),
            proptest::collection::vec((0.0f32..1.0, 0.0f32..1.0), vertices),
            proptest::collection::vec((-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0), vertices),
            proptest::collection::vec(
                (proptest::collection::vec(in_range, 3..6), 0u8..4, 0u8..6),
                1..10,
            ),
        )
            .prop_map(|(positions, uvs, normals, faces)| {
                let mut lines: Vec<String> = positions
                    .iter()
                    .map(|(x, y, z)| format!("v {x} {y} {z}"))
                    .collect();
                lines.extend(uvs.iter().map(|(u, v)| format!("vt {u} {v}")));
                lines.extend(normals.iter().map(|(x, y, z)| format!("vn {x} {y} {z}")));
                for (corners, form, extra) in faces {
                    match extra {
                        0 => lines.push("usemtl a".to_owned()),
                        1 => lines.push("usemtl b".to_owned()),
                        2 => lines.push("o part".to_owned()),
                        _ => {}
                    }
                    let corners: Vec<String> = corners
                        .iter()
                        .map(|i| match form {
                            0 => format!("{i}"),
                            1 => format!("{i}/{i}"),
                            2 => format!("{i}//{i}"),
                            _ => format!("{i}/{i}/{i}"),
                        })
                        .collect();
                    lines.push(format!("f {}", corners.join(" ")));
                }
                lines
            })
    })
}

/// An OBJ file: a well-formed body with 0–3 hostile lines inserted, and
/// sometimes a BOM, NUL or invalid UTF-8 bytes.
pub fn obj_file() -> impl Strategy<Value = Vec<u8>> {
    (
        valid_obj_body(),
        proptest::collection::vec((any::<prop::sample::Index>(), obj_line()), 0..4),
        text_file(Just(String::new()), 1),
    )
        .prop_map(|(mut lines, hostile, noise)| {
            for (at, line) in hostile {
                let i = at.index(lines.len() + 1);
                lines.insert(i, line);
            }
            // `noise` is a BOM and/or bad bytes around an empty line.
            let mut bytes = lines.join("\n").into_bytes();
            for (i, byte) in noise.into_iter().enumerate() {
                let at = (i * 7919) % (bytes.len() + 1);
                bytes.insert(at, byte);
            }
            bytes
        })
}

/// Byte edits: (position, operation, byte).
pub fn mutations() -> impl Strategy<Value = Vec<(prop::sample::Index, u8, u8)>> {
    proptest::collection::vec((any::<prop::sample::Index>(), 0u8..4, any::<u8>()), 1..4)
}

pub fn mutate(bytes: &[u8], edits: &[(prop::sample::Index, u8, u8)]) -> Vec<u8> {
    let mut out = bytes.to_vec();
    for (at, op, byte) in edits {
        if out.is_empty() {
            out.push(*byte);
            continue;
        }
        let i = at.index(out.len());
        match op {
            0 => out[i] = *byte,
            1 => out.insert(i, *byte),
            2 => {
                out.remove(i);
            }
            _ => {
                // Duplicate a line-sized chunk: repeated statements.
                let end = (i + 40).min(out.len());
                let chunk = out[i..end].to_vec();
                out.splice(i..i, chunk);
            }
        }
    }
    out
}

/// Replaces the `k`-th number of `text` (counting from `start`) by `value`.
pub fn replace_numbers(text: &str, edits: &[(prop::sample::Index, String)]) -> String {
    let spans: Vec<(usize, usize)> = {
        let bytes = text.as_bytes();
        let mut spans = Vec::new();
        let mut i = 0;
        while i < bytes.len() {
            if bytes[i].is_ascii_digit() {
                let start = i;
                while i < bytes.len()
                    && (bytes[i].is_ascii_digit() || matches!(bytes[i], b'.' | b'e' | b'-'))
                {
                    i += 1;
                }
                spans.push((start, i));
            } else {
                i += 1;
            }
        }
        spans
    };
    if spans.is_empty() {
        return text.to_owned();
    }
    let mut chosen: Vec<(usize, usize, &str)> = edits
        .iter()
        .map(|(at, value)| {
            let (a, b) = spans[at.index(spans.len())];
            (a, b, value.as_str())
        })
        .collect();
    chosen.sort_by_key(|c| std::cmp::Reverse(c.0));
    chosen.dedup_by_key(|c| c.0);
    let mut out = text.to_owned();
    for (a, b, value) in chosen {
        out.replace_range(a..b, value);
    }
    out
}

pub fn hostile_number() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("NaN".to_owned()),
        Just("inf".to_owned()),
        Just("-inf".to_owned()),
        Just("1e39".to_owned()),
        Just("-1".to_owned()),
        Just("0".to_owned()),
        Just("4294967295".to_owned()),
        Just("99999999999999999999".to_owned()),
        Just("1e-40".to_owned()),
        (0u32..100_000).prop_map(|v| v.to_string()),
        (-1e6f64..1e6).prop_map(|v| format!("{v}")),
    ]
}

/// An OBJ like a CAD export: `parts` objects of one triangle each (every
/// `degenerate_every`-th one degenerate, 0 for none), switching between
/// `materials` materials of an MTL that does not exist.
pub fn parts_obj(parts: usize, materials: usize, degenerate_every: usize) -> Vec<u8> {
    let mut text = String::with_capacity(parts * 64);
    for i in 0..parts {
        let (x, z) = ((i % 512) as f32 * 0.01, (i / 512) as f32 * 0.01);
        let top = if degenerate_every > 0 && i % degenerate_every == 0 {
            0.0
        } else {
            0.008
        };
        text += &format!("o part{i}\n");
        if materials > 0 {
            text += &format!("usemtl m{}\n", i % materials);
        }
        text += &format!(
            "v {x} 0 {z}\nv {} 0 {z}\nv {x} {top} {z}\nf -3 -2 -1\n",
            x + 0.008
        );
    }
    text.into_bytes()
}

/// A scene file of `objects` objects sharing mesh 0, a sphere of
/// `segments` × `rings` (clamped by the loader), with one material.
pub fn instanced_scene(objects: usize, segments: u32, rings: u32) -> String {
    let mut text = format!(
        "(name: \"instances\", meshes: [Sphere(radius: 0.1, segments: {segments}, rings: {rings})], \
         materials: [(name: \"m\", model: Lambertian)], objects: [\n"
    );
    for i in 0..objects {
        text += &format!(
            "(name: \"s{i}\", mesh: 0, material: 0, translation: ({}, 0.0, {})),\n",
            (i % 256) as f32 * 0.3,
            (i / 256) as f32 * 0.3
        );
    }
    text += "], lights: [], camera: (target: (0.0, 0.0, 0.0), distance: 8.0, yaw: 0.0, pitch: 0.3, \
             fov_y_degrees: 40.0, near: 0.1, far: 100.0), ambient: (0.1, 0.1, 0.1), background: (0.0, 0.0, 0.0))\n";
    text
}
