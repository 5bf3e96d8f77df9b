//! The contract document must match the code, so that outside tools can rely on it.

use mfnp_shared::msg::layout::{all_layouts, render_markdown};

#[test]
fn contract_document_matches_the_types() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/contract.md");
    let doc = std::fs::read_to_string(path).unwrap_or_default();
    let want = render_markdown();
    if std::env::var_os("MFNP_WRITE_CONTRACT").is_some() {
        std::fs::write(path, &want).unwrap();
        return;
    }
    assert!(doc == want, "docs/contract.md is stale: run `MFNP_WRITE_CONTRACT=1 cargo test -p mfnp-shared --test contract_layout`");
}

#[test]
fn fields_do_not_overlap_and_fill_the_type() {
    for l in all_layouts() {
        let mut end = 0;
        for f in &l.fields {
            assert!(f.offset >= end, "{}.{} overlaps", l.type_name, f.name);
            end = f.offset + f.size;
        }
        assert!(
            end <= l.size && l.size - end < l.align,
            "{} has unlisted bytes",
            l.type_name
        );
        // No implicit padding: every gap is an explicit `_pad` field, so ctypes sees the same.
        let listed: usize = l.fields.iter().map(|f| f.size).sum();
        assert_eq!(listed, l.size, "{} has implicit padding", l.type_name);
        println!("{} {} {}", l.type_name, l.size, l.align);
    }
}
