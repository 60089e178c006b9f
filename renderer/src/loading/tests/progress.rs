//! Tests of `loading/progress.rs`.

use super::*;

#[test]
fn progress_maps_stages_onto_the_bar_and_never_moves_back() {
    let progress = LoadProgress::new();
    progress.report(LoadStage::PARSE, 1, 2);
    let half_parse = (LoadStage::PARSE.start + LoadStage::PARSE.end) / 2.0;
    assert!((progress.fraction() - half_parse).abs() < 1e-6);
    assert_eq!(progress.stage(), "parsing");
    progress.report(LoadStage::SCAN, 0, 1);
    assert!(
        (progress.fraction() - half_parse).abs() < 1e-6,
        "moved back"
    );
    progress.report(LoadStage::UPLOAD, 1, 1);
    assert_eq!(progress.fraction(), 1.0);
}

#[test]
fn a_cancelled_reader_stops_with_an_error() {
    let bytes = vec![b'x'; 3 * REPORT_EVERY_BYTES];
    let progress = LoadProgress::new();
    let mut reader = ProgressReader::new(&bytes, &progress, LoadStage::PARSE);
    let mut chunk = vec![0u8; REPORT_EVERY_BYTES];
    for _ in 0..2 {
        assert_eq!(reader.read(&mut chunk).ok(), Some(REPORT_EVERY_BYTES));
    }
    assert!(
        progress.fraction() > LoadStage::PARSE.start,
        "the bytes read were not reported"
    );
    progress.cancel();
    let mut line = String::new();
    let error = reader.read_line(&mut line).err();
    assert_eq!(
        error.map(|e| e.kind()),
        Some(CANCELLED_KIND),
        "a read after cancel went on"
    );
    assert!(matches!(progress.check(), Err(RendererError::Cancelled)));
}
