#!/usr/bin/env python3
"""Every relative link in README.md, docs/ and results/ points at a file that exists, and
every #anchor at a heading of that page (GitHub's heading slugs).
    python3 tests/cli/doc_links_test.py SOURCE_DIR
"""
import functools
import pathlib
import re
import sys

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
HEADING = re.compile(r"^#{1,6}\s+(.*?)\s*$")
FENCE = re.compile(r"^```")


def slug(title):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    title = re.sub(r"[^\w\- ]", "", title.lower())
    return title.replace(" ", "-")


def prose_lines(page):
    """A page's lines outside fenced code blocks (a '#' there is a shell comment, not a heading)."""
    fenced = False
    for line in page.read_text(encoding="utf-8").splitlines():
        if FENCE.match(line):
            fenced = not fenced
        elif not fenced:
            yield line


@functools.lru_cache(maxsize=None)
def anchors(page):
    """The anchors of a page's headings, repeated titles numbered as GitHub does."""
    seen, found = {}, set()
    for line in prose_lines(page):
        match = HEADING.match(line)
        if not match:
            continue
        base = slug(match.group(1))
        count = seen.get(base, 0)
        found.add(base if count == 0 else f"{base}-{count}")
        seen[base] = count + 1
    return found


def broken_links(page, root):
    """The links of one page that do not resolve, as 'page: target (why)'."""
    problems = []
    for line in prose_lines(page):
        for target in LINK.findall(line):
            if re.match(r"^[a-z]+:", target):  # http:, https:, mailto:
                continue
            path, _, anchor = target.partition("#")
            where = (page.parent / path).resolve() if path else page
            if not where.exists():
                problems.append(f"{page.relative_to(root)}: {target} (no such file)")
            elif anchor and where.suffix == ".md" and anchor not in anchors(where):
                problems.append(f"{page.relative_to(root)}: {target} (no such heading)")
    return problems


def main():
    root = pathlib.Path(sys.argv[1]).resolve()
    pages = [root / "README.md", *sorted((root / "docs").rglob("*.md")), *sorted((root / "results").rglob("*.md"))]
    problems = [p for page in pages for p in broken_links(page, root)]
    for problem in problems:
        print("doc_links:", problem)
    links = sum(len(LINK.findall(page.read_text(encoding="utf-8"))) for page in pages)
    print(f"doc_links: {len(pages)} pages, {links} links, {len(problems)} broken")
    return 1 if problems or links < 20 else 0


if __name__ == "__main__":
    sys.exit(main())
