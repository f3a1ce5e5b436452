//! Behaviour of the ROS map_server loader: modes, negate, both PGM kinds,
//! 16-bit images, the y flip, export round trips, files on disk and bad input.

use avi_playground::formats::ros::*;
use avi_playground::sim::grid::Grid;
use glam::DVec2;

const FREE: RosMapOptions = RosMapOptions { unknown_as_free: true };
const BLOCKED: RosMapOptions = RosMapOptions { unknown_as_free: false };

/// A YAML file with resolution 0.05 and origin (-1, 2), plus `extra` lines.
fn yaml(extra: &str) -> String {
    format!("image: office.pgm\nresolution: 0.05\norigin: [-1.0, 2.0, 0.0]\n{extra}")
}

/// A P5 image (16-bit when `maxval` is above 255), as map_saver writes it.
fn p5(w: usize, h: usize, maxval: u16, px: &[u16]) -> Vec<u8> {
    Pgm { width: w, height: h, maxval, pixels: px.to_vec() }.encode(false, "CREATOR: map_saver.cpp 0.050 m/pix")
}

/// The same image as plain P2 text.
fn p2(w: usize, h: usize, maxval: u16, px: &[u16]) -> Vec<u8> {
    Pgm { width: w, height: h, maxval, pixels: px.to_vec() }.encode(true, "plain")
}

/// Pixels from text rows, top row first: '#' black (0), '.' white (254), '?' grey (205).
fn pixels(rows: &[&str]) -> Vec<u16> {
    rows.iter().flat_map(|r| r.chars().map(|c| [0, 254, 205][".?".find(c).map_or(0, |i| i + 1)])).collect()
}

/// Asserts grid cell (column c, image row r) against `want(r, c)` for every pixel.
fn assert_cells(g: &Grid, want: impl Fn(usize, usize) -> bool) {
    let h = g.height();
    for r in 0..h {
        for c in 0..g.width() {
            let gy = (h - 1 - r) as i64;
            assert_eq!(g.blocked(c as i64, gy), want(r, c), "image row {r}, column {c} (gy {gy})");
        }
    }
}

const ROWS_7X5: [&str; 5] = ["#######", "#..?..#", "#.#?#.#", "#.....#", "##?####"];

fn err(yaml_text: &str, image: &[u8]) -> String {
    load_ros_map(yaml_text, "office.yaml", image, BLOCKED).unwrap_err()
}

#[test]
fn trinary_7x5_matches_each_pixel_with_the_y_flip() {
    let px = pixels(&ROWS_7X5);
    for image in [p5(7, 5, 255, &px), p2(7, 5, 255, &px)] {
        let m = load_ros_map(&yaml(""), "office.yaml", &image, BLOCKED).unwrap();
        assert_eq!((m.grid.width(), m.grid.height()), (7, 5));
        assert_cells(&m.grid, |r, c| ROWS_7X5[r].as_bytes()[c] != b'.');
        assert_eq!((m.occupied_cells, m.free_cells, m.unknown_cells), (21, 11, 3));
        assert_eq!((m.image.as_str(), m.yaw), ("office.pgm", 0.0));
        let m = load_ros_map(&yaml(""), "office.yaml", &image, FREE).unwrap();
        assert_cells(&m.grid, |r, c| ROWS_7X5[r].as_bytes()[c] == b'#');
    }
}

#[test]
fn bottom_left_pixel_sits_at_origin() {
    // 3x2 image: only the bottom-left pixel is black, the top-right grey.
    let m = load_ros_map(&yaml(""), "office.yaml", &p5(3, 2, 255, &[254, 254, 205, 0, 254, 254]), FREE).unwrap();
    let g = &m.grid;
    assert_eq!(g.origin(), DVec2::new(-1.0, 2.0));
    assert_eq!(g.resolution(), 0.05);
    assert_eq!(g.cell_of(DVec2::new(-1.0 + 0.01, 2.0 + 0.01)), (0, 0));
    assert!(g.blocked(0, 0));
    assert_eq!(g.blocked_count(), 1);
    assert_eq!(m.unknown_cells, 1);
    let m = load_ros_map(&yaml(""), "office.yaml", &p5(3, 2, 255, &[254, 254, 205, 0, 254, 254]), BLOCKED).unwrap();
    assert!(m.grid.blocked(2, 1) && !m.grid.blocked(0, 1), "top-right pixel is gy = height - 1");
}

#[test]
fn one_by_one_maps_load() {
    for (p, occupied) in [(0, true), (254, false)] {
        let m = load_ros_map(&yaml(""), "office.yaml", &p2(1, 1, 255, &[p]), BLOCKED).unwrap();
        assert_eq!((m.grid.width(), m.grid.height(), m.grid.blocked(0, 0)), (1, 1, occupied));
    }
}

#[test]
fn negate_makes_white_occupied() {
    // occ = p / 255: 0 free, 254 and 205 (0.80) occupied, 128 (0.50) unknown.
    let image = p5(4, 1, 255, &[0, 254, 205, 128]);
    for negate in ["negate: 1", "negate: true", "negate: \"1\""] {
        let m = load_ros_map(&yaml(negate), "office.yaml", &image, FREE).unwrap();
        assert_cells(&m.grid, |_, c| c == 1 || c == 2);
        assert_eq!((m.occupied_cells, m.free_cells, m.unknown_cells), (2, 1, 1));
    }
    let m = load_ros_map(&yaml("negate: false"), "office.yaml", &image, FREE).unwrap();
    assert_cells(&m.grid, |_, c| c == 0);
}

#[test]
fn scale_mode_counts_in_between_as_unknown() {
    // occ = (255 - p) / 255: 100 is 0.61 (between the thresholds), 210 is 0.18.
    let image = p2(4, 1, 255, &[100, 210, 80, 255]);
    let m = load_ros_map(&yaml("mode: scale"), "office.yaml", &image, BLOCKED).unwrap();
    assert_cells(&m.grid, |_, c| c == 0 || c == 2);
    assert_eq!((m.occupied_cells, m.free_cells, m.unknown_cells), (1, 2, 1));
}

#[test]
fn thresholds_from_the_yaml_are_strict() {
    // With occupied_thresh 0.5 and free_thresh 0.4: 127 is occ 0.502, 128 is 0.498.
    let image = p5(4, 1, 255, &[127, 128, 153, 154]);
    let m = load_ros_map(&yaml("occupied_thresh: 0.5\nfree_thresh: 0.4"), "office.yaml", &image, FREE).unwrap();
    assert_eq!((m.occupied_cells, m.free_cells, m.unknown_cells), (1, 1, 2));
    assert_cells(&m.grid, |_, c| c == 0);
}

#[test]
fn raw_mode_reads_percent_and_ignores_negate() {
    // Default thresholds 0.65 / 0.196: 0 and 19 free, 20..=65 unknown, 66..=100 occupied, above 100 unknown.
    let px = [0, 19, 20, 65, 66, 100, 101, 205, 255];
    let want = [Some(false), Some(false), None, None, Some(true), Some(true), None, None, None];
    for negate in ["negate: 0", "negate: 1"] {
        let text = yaml(&format!("mode: raw\n{negate}"));
        let m = load_ros_map(&text, "office.yaml", &p5(9, 1, 255, &px), BLOCKED).unwrap();
        assert_cells(&m.grid, |_, c| want[c] != Some(false));
        assert_eq!((m.occupied_cells, m.free_cells, m.unknown_cells), (2, 2, 5));
    }
    // 16-bit raw pixels are rescaled to 0..=255 first, like nav2's image loader.
    let m = load_ros_map(&yaml("mode: raw"), "office.yaml", &p5(2, 1, 65535, &[0, 100 * 257]), BLOCKED).unwrap();
    assert_eq!((m.free_cells, m.occupied_cells), (1, 1));
}

#[test]
fn sixteen_bit_and_odd_maxval_images_scale_by_maxval() {
    // maxval 65535: 0 occupied, 65535 free, 52000 is occ 0.21 (unknown).
    let px = [0, 65535, 52000, 65535, 0, 0];
    for image in [p5(3, 2, 65535, &px), p2(3, 2, 65535, &px)] {
        let pgm = decode_pgm(&image, "office.pgm").unwrap();
        assert_eq!((pgm.width, pgm.height, pgm.maxval, pgm.pixels.as_slice()), (3, 2, 65535, &px[..]));
        let m = load_ros_map(&yaml(""), "office.yaml", &image, FREE).unwrap();
        assert_cells(&m.grid, |r, c| px[r * 3 + c] == 0);
        assert_eq!(m.unknown_cells, 1);
    }
    // maxval 1000 is still 16-bit; maxval 100 is 8-bit with white = 100.
    let m = load_ros_map(&yaml(""), "office.yaml", &p5(2, 1, 1000, &[1000, 0]), BLOCKED).unwrap();
    assert_eq!((m.free_cells, m.occupied_cells), (1, 1));
    let m = load_ros_map(&yaml(""), "office.yaml", &p2(3, 1, 100, &[100, 0, 50]), BLOCKED).unwrap();
    assert_eq!((m.free_cells, m.occupied_cells, m.unknown_cells), (1, 1, 1));
}

#[test]
fn header_comments_are_skipped_in_both_kinds() {
    let plain = b"P2 # kind\n# whole line\n3 # width\n# between\n1\n255 # maxval\n0 # a pixel\n254\t205";
    let pgm = decode_pgm(plain, "c.pgm").unwrap();
    assert_eq!((pgm.width, pgm.height, pgm.pixels), (3, 1, vec![0, 254, 205]));
    let mut binary = b"P5\n# one\n# two\n3\n# three\n1 255\n".to_vec();
    binary.extend([0u8, 254, 205, 9, 9]); // trailing bytes (a next image) are ignored
    assert_eq!(decode_pgm(&binary, "c.pgm").unwrap().pixels, vec![0, 254, 205]);
    // A P5 raster may begin with bytes that look like whitespace or '#'.
    let mut tricky = b"P5 2 1 255\n".to_vec();
    tricky.extend([b'#', b' ']);
    assert_eq!(decode_pgm(&tricky, "c.pgm").unwrap().pixels, vec![35, 32]);
}

#[test]
fn yaml_tolerates_comments_quotes_crlf_and_unknown_keys() {
    let text = "\u{feff}---\r\n# map_saver output\r\nimage: 'my office.pgm'   # quoted\r\n\r\nresolution: \"0.05\"\r\n\
                origin: [ -1.5 , 2 , 0.25 ]\r\nnegate: 0\r\noccupied_thresh: 0.65\r\nfree_thresh: 0.196 # default\r\n\
                mode: \"trinary\"\r\nsaved_by: some_tool\r\nextras:\r\n  nested: 1\r\n  - item\r\n";
    let meta = parse_ros_yaml(text, "office.yaml").unwrap();
    assert_eq!(meta.image, "my office.pgm");
    assert_eq!((meta.resolution, meta.origin, meta.negate), (0.05, [-1.5, 2.0, 0.25], false));
    assert_eq!((meta.occupied_thresh, meta.free_thresh, meta.mode), (0.65, 0.196, RosMapMode::Trinary));
    let defaults = parse_ros_yaml("image: m.pgm\nresolution: 1\norigin: [0, 0, 0]", "m.yaml").unwrap();
    assert_eq!((defaults.occupied_thresh, defaults.free_thresh, defaults.negate), (0.65, 0.196, false));
    assert_eq!(defaults.mode, RosMapMode::Trinary);
    // The yaw is reported, the grid stays axis-aligned.
    let m = load_ros_map(text, "office.yaml", &p5(1, 1, 255, &[0]), BLOCKED).unwrap();
    assert_eq!((m.yaw, m.grid.origin(), m.image.as_str()), (0.25, DVec2::new(-1.5, 2.0), "my office.pgm"));
}

#[test]
fn encode_then_load_round_trips() {
    let rows = ["#######", "#..#..#", "#.....#", "#.##..#", "##...##"];
    let grid = Grid::from_rows(&rows, 0.05, DVec2::new(-3.25, 1.5)).unwrap();
    for name in ["office.pgm", "my \"odd\" map #2.pgm"] {
        let (text, image) = encode_ros_map(&grid, name);
        let m = load_ros_map(&text, "office.yaml", &image, BLOCKED).unwrap();
        assert_eq!(m.grid, grid);
        assert_eq!((m.image.as_str(), m.unknown_cells, m.occupied_cells), (name, 0, grid.blocked_count()));
        assert_eq!(m.free_cells, 35 - grid.blocked_count());
        assert_eq!(m.grid.to_rows(), rows);
    }
    let one = Grid::new(1, 1, 0.1, DVec2::new(0.1, -0.3)).unwrap();
    let (text, image) = encode_ros_map(&one, "one.pgm");
    assert_eq!(load_ros_map(&text, "one.yaml", &image, BLOCKED).unwrap().grid, one);
}

#[test]
fn load_ros_map_file_reads_the_image_beside_the_yaml() {
    let dir = std::env::temp_dir().join(format!("avi-rosmap-test-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("maps")).unwrap();
    let grid = Grid::from_rows(&["#..", "..#"], 0.1, DVec2::new(1.0, -2.0)).unwrap();
    let (text, image) = encode_ros_map(&grid, "maps/office.pgm");
    std::fs::write(dir.join("office.yaml"), &text).unwrap();
    std::fs::write(dir.join("maps/office.pgm"), &image).unwrap();
    let m = load_ros_map_file(&dir.join("office.yaml"), BLOCKED).unwrap();
    assert_eq!(m.grid, grid);
    // An absolute image path is used as it is.
    let abs = dir.join("maps/office.pgm");
    let (text, _) = encode_ros_map(&grid, abs.to_str().unwrap());
    std::fs::write(dir.join("abs.yaml"), &text).unwrap();
    assert_eq!(load_ros_map_file(&dir.join("abs.yaml"), BLOCKED).unwrap().grid, grid);
    // A missing image names the YAML, the image value and the resolved path.
    let (text, _) = encode_ros_map(&grid, "gone.pgm");
    std::fs::write(dir.join("gone.yaml"), &text).unwrap();
    let e = load_ros_map_file(&dir.join("gone.yaml"), BLOCKED).unwrap_err();
    assert!(e.contains("gone.yaml: cannot read image \"gone.pgm\"") && e.contains(&*dir.to_string_lossy()), "{e}");
    let e = load_ros_map_file(&dir.join("nothing.yaml"), BLOCKED).unwrap_err();
    assert!(e.contains("nothing.yaml: cannot read"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_yaml_is_rejected_with_the_reason() {
    let ok_image = p5(1, 1, 255, &[0]);
    let base = "image: office.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
    let cases: &[(&str, &str)] = &[
        ("image: office.pgm\norigin: [0, 0, 0]", "office.yaml: missing key `resolution`"),
        ("resolution: 0.05\norigin: [0, 0, 0]", "office.yaml: missing key `image`"),
        ("image: office.pgm\nresolution: 0.05", "office.yaml: missing key `origin`"),
        (
            "image: office.pgm\nresolution: abc\norigin: [0, 0, 0]",
            "office.yaml: `resolution` must be a positive number, got \"abc\"",
        ),
        ("image: office.pgm\nresolution: -0.05\norigin: [0, 0, 0]", "`resolution` must be a positive number"),
        ("image: office.pgm\nresolution: inf\norigin: [0, 0, 0]", "`resolution` must be a positive number"),
        ("image: office.pgm\nresolution: 0.05\norigin: [0, 0]", "`origin` must be a list [x, y, yaw]"),
        (
            "image: office.pgm\nresolution: 0.05\norigin: [0, x, 0]",
            "`origin` must be a list [x, y, yaw] of three numbers, got \"[0, x, 0]\"",
        ),
        ("image: office.pgm\nresolution: 0.05\norigin: 0", "`origin` must be a list"),
        ("image: office.pgm\nresolution: 0.05\norigin:\n  - 0\n  - 0\n  - 0", "`origin` must be a list"),
        (
            "image: \"office.pgm\nresolution: 0.05\norigin: [0, 0, 0]",
            "office.yaml: `image`: unterminated quoted string",
        ),
        ("image: ''\nresolution: 0.05\norigin: [0, 0, 0]", "`image` must name the image file"),
        ("image office.pgm\nresolution: 0.05", "office.yaml: line 1: expected `key: value`"),
        ("image: a.pgm\nresolution:0.05", "line 2: expected `key: value` (a space after the colon)"),
        ("image: a.pgm\nimage: b.pgm", "line 2: duplicate key `image`"),
    ];
    for (text, want) in cases {
        let e = err(text, &ok_image);
        assert!(e.contains(want), "{text:?}: got {e:?}, want {want:?}");
    }
    let extra: &[(&str, &str)] = &[
        ("negate: 2", "`negate` must be 0 or 1 (or true/false), got \"2\""),
        ("mode: fancy", "`mode` must be trinary, scale or raw, got \"fancy\""),
        ("occupied_thresh: 1.5", "`occupied_thresh` must be a number from 0 to 1, got \"1.5\""),
        ("free_thresh: -0.1", "`free_thresh` must be a number from 0 to 1"),
        ("free_thresh: 0.7", "office.yaml: free_thresh 0.7 must be below occupied_thresh 0.65"),
        ("free_thresh: 0.65", "free_thresh 0.65 must be below occupied_thresh 0.65"),
    ];
    for (line, want) in extra {
        let e = err(&format!("{base}{line}"), &ok_image);
        assert!(e.contains(want), "{line:?}: got {e:?}, want {want:?}");
    }
}

#[test]
fn bad_images_are_rejected_with_the_reason() {
    let mut truncated = p5(20, 10, 255, &[0; 200]);
    truncated.truncate(truncated.len() - 50);
    let mut truncated16 = p5(2, 2, 65535, &[0; 4]);
    truncated16.truncate(truncated16.len() - 2);
    let too_few = p2(6, 5, 255, &[0; 30]);
    let too_few = String::from_utf8(too_few).unwrap().replacen("6 5", "7 5", 1).into_bytes();
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (truncated, "office.pgm: truncated image: header says 20x10 (200 bytes) but 150 bytes follow"),
        (truncated16, "truncated image: header says 2x2 (8 bytes) but 6 bytes follow"),
        (b"P5\n2 2\n255".to_vec(), "header says 2x2 (4 bytes) but 0 bytes follow"),
        (too_few, "office.pgm: size mismatch: header says 7x5 (35 values) but 30 follow"),
        (b"P6\n1 1\n255\n\0\0\0".to_vec(), "office.pgm: not a PGM file (magic must be P5 or P2)"),
        (b"\x89PNG\r\n\x1a\n".to_vec(), "not a PGM file"),
        (Vec::new(), "not a PGM file"),
        (b"P".to_vec(), "not a PGM file"),
        (b"P5\n1 1\n0\n\0".to_vec(), "office.pgm: maxval 0 must be from 1 to 65535"),
        (b"P2\n1 1\n70000\n5".to_vec(), "maxval 70000 must be from 1 to 65535"),
        (b"P5\n0 5\n255\n".to_vec(), "image size 0x5: both sides must be at least 1 pixel"),
        (b"P5\n5000 1\n255\n".to_vec(), "image size 5000x1: at most 4096 pixels a side"),
        (b"P5\n99999999999999999999999 1\n255\n".to_vec(), "at most 4096 pixels a side"),
        (b"P5 10".to_vec(), "office.pgm: bad PGM header: expected the height, found the end of the file"),
        (b"P5 10 x".to_vec(), "expected the height, found 'x'"),
        (b"P5 1 1 255x".to_vec(), "expected one whitespace after maxval, found 'x'"),
        (b"P2 2 1 255 0 300".to_vec(), "pixel value 300 at row 0, column 1 exceeds maxval 255"),
        (b"P2 2 1 255 0 99999999999999999999999".to_vec(), "exceeds maxval 255"),
        (b"P5 2 1 100\n\x05\xc8".to_vec(), "pixel value 200 at row 0, column 1 exceeds maxval 100"),
        (b"P2 2 1 255 0 12x".to_vec(), "office.pgm: bad pixel value \"12x\" (plain PGM needs whole numbers)"),
        (b"P2 2 1 255 0 -1".to_vec(), "bad pixel value \"-1\""),
    ];
    for (image, want) in &cases {
        let e = err(&yaml(""), image);
        assert!(e.contains(want), "{:?}: got {e:?}, want {want:?}", String::from_utf8_lossy(image));
    }
}

#[test]
fn from_parts_rejects_inconsistent_hand_built_input() {
    let meta = parse_ros_yaml(&yaml(""), "office.yaml").unwrap();
    let pgm = Pgm { width: 3, height: 2, maxval: 255, pixels: vec![0; 5] };
    let e = ros_map_from_parts(&meta, &pgm, BLOCKED, "office.yaml").unwrap_err();
    assert!(e.contains("office.pgm: 5 pixels do not fill a 3x2 image"), "{e}");
    let pgm = Pgm { width: 1, height: 1, maxval: 0, pixels: vec![0] };
    assert!(ros_map_from_parts(&meta, &pgm, BLOCKED, "office.yaml").unwrap_err().contains("maxval 0"));
    let pgm = Pgm { width: usize::MAX, height: 2, maxval: 255, pixels: vec![] };
    assert!(ros_map_from_parts(&meta, &pgm, BLOCKED, "office.yaml").is_err());
    let pgm = Pgm { width: 1, height: 1, maxval: 255, pixels: vec![0] };
    let bad = RosMapMeta { free_thresh: 0.9, ..meta.clone() };
    let e = ros_map_from_parts(&bad, &pgm, BLOCKED, "office.yaml").unwrap_err();
    assert!(e.contains("office.yaml: free_thresh 0.9 must be below occupied_thresh 0.65"), "{e}");
    let bad = RosMapMeta { resolution: f64::NAN, ..meta.clone() };
    assert!(ros_map_from_parts(&bad, &pgm, BLOCKED, "office.yaml").unwrap_err().contains("`resolution`"));
    let bad = RosMapMeta { origin: [0.0, f64::INFINITY, 0.0], ..meta };
    assert!(ros_map_from_parts(&bad, &pgm, BLOCKED, "office.yaml").unwrap_err().contains("`origin`"));
}

#[test]
fn every_prefix_and_random_bytes_never_panic() {
    let text = yaml("negate: 0\nmode: 'raw'\nfree_thresh: \"0.1\" # c\nx:\n  - y\n");
    let px = pixels(&ROWS_7X5);
    for image in [p5(7, 5, 255, &px), p2(7, 5, 255, &px), p5(2, 2, 65535, &[1, 2, 3, 4])] {
        for cut in 0..image.len() {
            let _ = decode_pgm(&image[..cut], "cut.pgm");
        }
    }
    for cut in (0..=text.len()).filter(|&i| text.is_char_boundary(i)) {
        let _ = parse_ros_yaml(&text[..cut], "cut.yaml");
    }
    let mut rng = avi_playground::sim::rng::Rng::new(0x2545_f491_4f6c_dd1d);
    let mut next = move || rng.next_u64();
    let alphabet = b"P25 \n#0123456789:[],'\"\\-.xyzimageorigin";
    for _ in 0..3000 {
        let len = (next() % 40) as usize;
        let bytes: Vec<u8> = (0..len).map(|_| alphabet[(next() % alphabet.len() as u64) as usize]).collect();
        let _ = decode_pgm(&bytes, "r.pgm");
        let _ = parse_ros_yaml(&String::from_utf8_lossy(&bytes), "r.yaml");
        let mut raw: Vec<u8> = (0..len).map(|_| next() as u8).collect();
        raw.splice(0..0, *b"P5 3 2 255\n");
        let _ = load_ros_map(&text, "r.yaml", &raw, FREE);
    }
}
