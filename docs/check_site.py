"""Check the built documentation in a real headless browser: every page opens, every internal link
resolves, every image loads, and no page logs a console error.

    python docs/check_site.py [--site docs/_build/html] [--screenshots DIR] [--browser /usr/bin/chromium]

Drives Debian's Chromium (``apt-get install chromium``) with playwright (``pip install playwright``; its
own browser download is not used). Each HTML page of the site is opened from disk (not the theme's fragments in ``_static/``); an internal link is
one to a file of the site (its target file must exist, and its ``#anchor`` an element of that page);
an image has loaded when its ``naturalWidth`` is above zero (the theme's lazily loaded images are
scrolled into view first). ``--screenshots DIR`` saves a full-page PNG of a few pages to look at.
Exit 1, listing each problem, when any check fails.
"""

import argparse
import sys
from pathlib import Path
from urllib.parse import unquote, urldefrag, urlparse

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run"]
SHOTS = ("index.html", "getting-started.html", "gallery/index.html", "gallery/plot_stresses.html",
         "tutorial.html", "api/generated/flexdyn.analysis.simulate.html", "scenes.html")


def internal_target(site, page, href):
    """``(file, anchor)`` that ``href`` on ``page`` points to inside the site, or None for an external link."""
    url = urlparse(href)
    if url.scheme not in ("", "file") or href.startswith(("mailto:", "javascript:")):
        return None
    path, anchor = urldefrag(unquote(url.path if url.scheme == "file" else href))
    target = Path(path) if url.scheme == "file" else (page.parent / path if path else page)
    return target.resolve(), anchor


def check(site, browser_path, screenshots=None):
    from playwright.sync_api import sync_playwright

    site = site.resolve()
    pages = sorted(page for page in site.rglob("*.html") if "_static" not in page.relative_to(site).parts)
    problems, anchors = [], {}
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=browser_path, args=FLAGS)
        tab = browser.new_page(viewport={"width": 1280, "height": 900})
        errors = []
        tab.on("console", lambda msg: errors.append(msg.text) if msg.type == "error" else None)
        tab.on("pageerror", lambda exc: errors.append(str(exc)))
        links = []
        for page in pages:
            errors.clear()
            name = page.relative_to(site).as_posix()
            response = tab.goto(page.as_uri(), wait_until="load")
            if response is not None and not response.ok:
                problems.append(f"{name}: does not open ({response.status})")
            anchors[page] = set(tab.eval_on_selector_all("[id]", "els => els.map(e => e.id)"))
            tab.eval_on_selector_all("img", "els => els.forEach(e => { e.loading = 'eager'; e.scrollIntoView(); })")
            tab.wait_for_load_state("load")
            tab.wait_for_function("() => Array.from(document.images).every(i => i.complete)", timeout=15_000)
            for src, width in tab.eval_on_selector_all("img", "els => els.map(e => [e.src, e.naturalWidth])"):
                if width == 0:
                    problems.append(f"{name}: image {src} does not load")
            hrefs = tab.eval_on_selector_all("a[href]", "els => els.map(e => e.getAttribute('href'))")
            links += [(page, href) for href in hrefs]
            problems += [f"{name}: console error: {text}" for text in errors]
            if screenshots and name in SHOTS:
                tab.evaluate("window.scrollTo(0, 0)")
                shot = Path(screenshots) / (name.replace("/", "_").removesuffix(".html") + ".png")
                shot.parent.mkdir(parents=True, exist_ok=True)
                tab.screenshot(path=str(shot), full_page=False)
        browser.close()
    checked = 0
    for page, href in links:
        target = internal_target(site, page, href)
        if target is None:
            continue
        checked += 1
        file, anchor = target
        if file.is_dir():
            file = file / "index.html"
        name = page.relative_to(site).as_posix()
        if not file.is_file():
            problems.append(f"{name}: link {href} points to a missing file")
        elif anchor and file.suffix == ".html" and anchor not in anchors.get(file, set()):
            problems.append(f"{name}: link {href} points to a missing anchor")
    return pages, checked, problems


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--site", type=Path, default=Path(__file__).resolve().parent / "_build" / "html")
    parser.add_argument("--screenshots", type=Path, help="save screenshots of a few pages here")
    parser.add_argument("--browser", default="/usr/bin/chromium", help="the Chromium executable")
    args = parser.parse_args(argv)
    if not (args.site / "index.html").is_file():
        print(f"{args.site}: no built site (build it: python -m sphinx -W --keep-going -b html docs docs/_build/html)",
              file=sys.stderr)
        return 2
    pages, links, problems = check(args.site, args.browser, args.screenshots)
    for problem in problems:
        print(problem)
    print(f"{len(pages)} pages, {links} internal links: {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
