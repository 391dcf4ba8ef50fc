"""Open a `colony report` page in headless Chromium (Debian's, driven by Playwright) and check it as a reader's
browser shows it: every image decodes with a non-zero size, nothing is written to the console, no script error,
no failed request; then take a full-page screenshot.

Usage: python report_browser_check.py REPORT_HTML OUT_PNG CHROMIUM. Exits 1 with the reasons when a check fails."""
import pathlib
import sys

from playwright.sync_api import sync_playwright

html, out, chromium = pathlib.Path(sys.argv[1]).resolve(), sys.argv[2], sys.argv[3]
console, errors = [], []
with sync_playwright() as p:
    browser = p.chromium.launch(executable_path=chromium, args=["--no-sandbox", "--disable-gpu"])
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    page.on("console", lambda m: console.append(f"{m.type}: {m.text}"))
    page.on("pageerror", lambda e: errors.append(f"script error: {e}"))
    page.on("requestfailed", lambda r: errors.append(f"request failed: {r.url[:100]}"))
    page.goto(html.as_uri(), wait_until="load")
    images = page.evaluate(
        """async () => {
            const out = [];
            for (const img of document.images) {
                let decoded = true;
                try { await img.decode(); } catch (e) { decoded = false; }
                out.push({alt: img.alt, decoded, w: img.naturalWidth, h: img.naturalHeight});
            }
            return out;
        }"""
    )
    page.screenshot(path=out, full_page=True)
    title = page.title()
    browser.close()

fails = list(errors) + [f"console {m}" for m in console]
if not images:
    fails.append("the page has no images")
for img in images:
    if not img["decoded"] or img["w"] == 0 or img["h"] == 0:
        fails.append(f"image {img['alt']!r} does not decode ({img['w']} × {img['h']})")
size = pathlib.Path(out).stat().st_size if pathlib.Path(out).exists() else 0
if size < 20_000:
    fails.append(f"the screenshot is {size} bytes: a blank page?")
print(f"title {title!r}; {len(images)} images decoded; screenshot {size} bytes; console messages {len(console)}")
if fails:
    print("\n".join(fails))
    sys.exit(1)
print("ok")
