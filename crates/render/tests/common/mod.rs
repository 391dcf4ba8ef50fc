//! Test helpers: PNG decoding and a minimal XML well-formedness check.
#![allow(dead_code)]

/// Decode a PNG with the png crate: (width, height, RGBA8 pixels, pixels per metre).
pub fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>, Option<u32>) {
    let mut dec = png::Decoder::new(bytes);
    dec.set_transformations(png::Transformations::EXPAND);
    let mut reader = dec.read_info().expect("PNG header");
    let ppm = reader.info().pixel_dims.map(|p| p.xppu);
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG frame");
    let px = &buf[..info.buffer_size()];
    let rgba = match info.color_type {
        png::ColorType::Rgba => px.to_vec(),
        png::ColorType::Rgb => px.chunks_exact(3).flat_map(|c| [c[0], c[1], c[2], 255]).collect(),
        other => panic!("unexpected colour type {other:?}"),
    };
    (info.width, info.height, rgba, ppm)
}

/// Check that `s` is well-formed XML as far as tags go (balanced, properly nested, quoted
/// attributes) and return the element names in document order.
pub fn xml_elements(s: &str) -> Result<Vec<String>, String> {
    let mut stack: Vec<String> = Vec::new();
    let mut names = Vec::new();
    let mut rest = s;
    while let Some(i) = rest.find('<') {
        let text = &rest[..i];
        if text.contains('>') {
            return Err(format!("stray '>' in text near {:?}", &text[..text.len().min(40)]));
        }
        rest = &rest[i..];
        let end = rest.find('>').ok_or("unterminated tag")?;
        let tag = &rest[1..end];
        rest = &rest[end + 1..];
        if tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack.pop().ok_or(format!("closing </{name}> without opening"))?;
            if open != name.trim() {
                return Err(format!("</{name}> closes <{open}>"));
            }
            continue;
        }
        let self_closing = tag.ends_with('/');
        let body = tag.trim_end_matches('/');
        let name: String = body.chars().take_while(|c| !c.is_whitespace()).collect();
        if name.is_empty() {
            return Err("empty tag name".into());
        }
        // attributes: name="value" pairs
        let mut attrs = body[name.len()..].trim();
        while !attrs.is_empty() {
            let eq = attrs.find('=').ok_or(format!("attribute without value in <{name}>"))?;
            let after = attrs[eq + 1..].trim_start();
            let q = after.chars().next().ok_or("missing quote")?;
            if q != '"' && q != '\'' {
                return Err(format!("unquoted attribute in <{name}>"));
            }
            let close = after[1..].find(q).ok_or("unterminated attribute")?;
            if after[1..1 + close].contains('<') {
                return Err(format!("'<' inside attribute of <{name}>"));
            }
            attrs = after[close + 2..].trim_start();
        }
        names.push(name.clone());
        if !self_closing {
            stack.push(name);
        }
    }
    if let Some(open) = stack.pop() {
        return Err(format!("<{open}> never closed"));
    }
    Ok(names)
}

#[test]
fn xml_checker_rejects_broken_documents() {
    assert!(xml_elements("<a><b x=\"1\"/></a>").is_ok());
    assert!(xml_elements("<a><b></a>").is_err());
    assert!(xml_elements("<a x=1></a>").is_err());
    assert!(xml_elements("<a>").is_err());
}
