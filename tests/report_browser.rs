//! The HTML report as a person sees it: rendered by headless Chromium (Debian's `chromium`;
//! `.ci/run` installs it), the page loads without console errors, every embedded image
//! decodes and is drawn, the screenshot is not blank, and the rendered page has one claim
//! row per claim of the summaries, each with its verdict.
//!
//! Without Chromium the test fails under CI (`CI` set) or with `VS6D_REQUIRE_BROWSER=1`, and
//! otherwise says it is skipped. `VS6D_CHROMIUM` names another binary.

mod common;
mod report_fixture;

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::vs6d;
use report_fixture::{claims_in, write_results, DRAWN, MARK_RGB};

fn chromium() -> String {
    std::env::var("VS6D_CHROMIUM").unwrap_or_else(|_| "chromium".into())
}

/// Whether the browser is there; if not, whether the test must fail rather than skip.
fn browser_present() -> bool {
    let found = Command::new(chromium())
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !found {
        let required =
            std::env::var_os("CI").is_some() || std::env::var("VS6D_REQUIRE_BROWSER").is_ok_and(|v| v == "1");
        assert!(
            !required,
            "chromium not installed (apt-get install chromium, or scripts/report/install_chromium.sh)"
        );
        eprintln!("skipped: chromium not installed (apt-get install chromium)");
    }
    found
}

/// Run headless Chromium on `page` with `args`, in a fresh profile, for at most two minutes.
fn headless(page: &Path, args: &[&str], profile: &Path) -> Output {
    // Output to files, not pipes: the DOM is larger than a pipe holds until it is read.
    std::fs::create_dir_all(profile).unwrap();
    let (out_path, err_path) = (profile.join("stdout"), profile.join("stderr"));
    let mut child = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
            &format!("--user-data-dir={}", profile.join("profile").display()),
        ])
        .args(args)
        .arg(format!("file://{}", page.display()))
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path).unwrap())
        .stderr(std::fs::File::create(&err_path).unwrap())
        .spawn()
        .expect("chromium starts");
    let deadline = Instant::now() + Duration::from_secs(120);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if Instant::now() > deadline {
            child.kill().ok();
            child.wait().ok();
            panic!("chromium did not finish within two minutes");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    Output { status, stdout: std::fs::read(&out_path).unwrap(), stderr: std::fs::read(&err_path).unwrap() }
}

fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<[u8; 3]>) {
    let mut decoder = png::Decoder::new(bytes);
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG data that decodes");
    let channels = info.color_type.samples();
    let pixels = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|c| [c[0], c[1 % channels], c[2 % channels]])
        .collect();
    (info.width, info.height, pixels)
}

/// The number of separate patches of `rgb` in an image (4-connected), ignoring specks.
fn patches(width: u32, height: u32, pixels: &[[u8; 3]], rgb: [u8; 3]) -> usize {
    let (w, h) = (width as usize, height as usize);
    let mut seen = vec![false; w * h];
    let mut count = 0;
    for start in 0..w * h {
        if seen[start] || pixels[start] != rgb {
            continue;
        }
        let mut stack = vec![start];
        seen[start] = true;
        let mut size = 0;
        while let Some(i) = stack.pop() {
            size += 1;
            let (x, y) = (i % w, i / w);
            let next = [
                (x > 0).then(|| i - 1),
                (x + 1 < w).then(|| i + 1),
                (y > 0).then(|| i - w),
                (y + 1 < h).then(|| i + w),
            ];
            for j in next.into_iter().flatten() {
                if !seen[j] && pixels[j] == rgb {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
        if size > 100 {
            count += 1;
        }
    }
    count
}

/// The fixture's results in a temporary directory (kept alive by the first value) with
/// `vs6d-sim report` written into it: `results/report.html`.
fn fixture_report() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let results = dir.path().join("results");
    write_results(&results);
    let o = vs6d(&["report", results.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (dir, results)
}

#[test]
fn the_report_renders_in_chromium_with_every_image_and_claim() {
    if !browser_present() {
        return;
    }
    let (dir, results) = fixture_report();
    let page = results.join("report.html");

    // The page as the browser parsed it, after load.
    let dom = headless(&page, &["--dump-dom"], &dir.path().join("profile-dom"));
    let log = String::from_utf8_lossy(&dom.stderr).into_owned();
    assert!(dom.status.success(), "chromium failed: {log}");
    let console: Vec<&str> =
        log.lines().filter(|l| l.contains(":CONSOLE") || l.contains("Uncaught")).collect();
    assert!(console.is_empty(), "the page logged to the console: {console:#?}");
    let dom = String::from_utf8(dom.stdout).unwrap();
    assert!(
        dom.contains("<title>vs6d-sim: reproduction report</title>") && dom.trim_end().ends_with("</html>")
    );
    assert!(!dom.contains("<script"), "the page needs no script");

    // One rendered claim row per claim in the summaries, in order, each with its verdict.
    let claims = claims_in(&results);
    let rows: Vec<&str> = dom.split("<tr class=\"claim ").skip(1).collect();
    assert_eq!(rows.len(), claims.len(), "claim rows in the rendered page against claims in the summaries");
    for ((_, text, reproduced), row) in claims.iter().zip(&rows) {
        let class = match reproduced.as_bool() {
            Some(true) => "reproduced\"",
            Some(false) => "not-reproduced\"",
            None => "not-evaluated\"",
        };
        assert!(row.starts_with(class) && row.contains(&format!("<td>{text}</td>")), "{text}: {row}");
    }

    // Every embedded image is a PNG that decodes, with the fixture's size.
    let images: Vec<&str> = dom
        .split("<img src=\"data:image/png;base64,")
        .skip(1)
        .map(|rest| &rest[..rest.find('"').expect("a closed attribute")])
        .collect();
    // The headline figure (Fig. 3 (1)) is shown twice: on the first screen and in its section.
    assert_eq!(images.len(), DRAWN + 1);
    for data in &images {
        let bytes = vs6d_sim::report::decode(data).expect("base64");
        let (w, h, _) = decode_png(&bytes);
        assert!([(160, 120), (120, 90)].contains(&(w, h)), "{w} × {h}");
    }
    assert!(dom.contains("missing: fig3_2_image_pbvs.png"), "the left-out panel is marked");

    // The screenshot: not blank, and the browser drew every image (each has a patch of a
    // colour the page's styles never use).
    let shot = dir.path().join("shot.png");
    let o = headless(
        &page,
        &[&format!("--screenshot={}", shot.display()), "--window-size=1280,6000", "--hide-scrollbars"],
        &dir.path().join("profile-shot"),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (w, h, pixels) = decode_png(&std::fs::read(&shot).unwrap());
    let mut colours: Vec<[u8; 3]> = pixels.iter().step_by(7).copied().collect();
    colours.sort();
    colours.dedup();
    assert!(colours.len() > 50, "the screenshot is nearly blank: {} colours", colours.len());
    // The last image must be inside the screenshot for the count to mean anything.
    let bottom = pixels[(h as usize - 1) * w as usize..].iter().all(|p| *p == [255, 255, 255]);
    assert!(bottom, "the page is taller than the screenshot; raise --window-size");
    assert_eq!(patches(w, h, &pixels, MARK_RGB), DRAWN + 1, "images drawn in the screenshot");
}

/// The colours of the verdict matrix's cells (html.rs's styles).
const REPRODUCED_RGB: [u8; 3] = [0x2e, 0x8b, 0x57];
const NOT_REPRODUCED_RGB: [u8; 3] = [0xd4, 0x3c, 0x3c];
const NOT_EVALUATED_RGB: [u8; 3] = [0xb4, 0xb4, 0xb4];

#[test]
fn the_first_screen_shows_the_verdict_matrix_and_the_headline_figure() {
    if !browser_present() {
        return;
    }
    let (dir, results) = fixture_report();
    // A laptop's first screen, as a reader opens the page.
    let shot = dir.path().join("first.png");
    let o = headless(
        &results.join("report.html"),
        &[&format!("--screenshot={}", shot.display()), "--window-size=1280,900", "--hide-scrollbars"],
        &dir.path().join("profile-first"),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (w, h, pixels) = decode_png(&std::fs::read(&shot).unwrap());
    assert_eq!((w, h), (1280, 900));
    // Each verdict's cells in their colour (the fixture has 3 reproduced, 1 not reproduced and
    // 1 not evaluated; a cell is some 30 × 18 px, its mark drawn over it).
    for (name, rgb) in [
        ("reproduced", REPRODUCED_RGB),
        ("not reproduced", NOT_REPRODUCED_RGB),
        ("not evaluated", NOT_EVALUATED_RGB),
    ] {
        let n = pixels.iter().filter(|p| **p == rgb).count();
        assert!(n > 150, "no {name} cell on the first screen ({n} px of its colour)");
    }
    // The headline figure: the fixture panel's block, once, on the first screen.
    assert_eq!(patches(w, h, &pixels, MARK_RGB), 1, "the headline figure on the first screen");
}
