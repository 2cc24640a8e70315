#!/usr/bin/python3
"""Every relative link in README.md and docs/*.md resolves: the file (or folder) exists in the
checkout, and a `#fragment` names a heading of the target page (GitHub's anchor rules).

Runs without a build: `/usr/bin/python3 test/python/test_docs_links.py`; ctest runs it as
python_test_docs_links."""
import glob
import os
import re
import unittest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

# [text](target) and ![alt](target); the target ends at whitespace or ')'.
LINK_RE = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
HEADING_RE = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
FENCE_RE = re.compile(r"^\s*(```|~~~)")


def pages():
    return [os.path.join(REPO, "README.md")] + sorted(glob.glob(os.path.join(REPO, "docs", "*.md")))


def strip_code(lines):
    """The lines outside fenced and indented code blocks, with inline code removed, numbered."""
    in_fence = False
    for number, line in enumerate(lines, 1):
        if FENCE_RE.match(line):
            in_fence = not in_fence
            continue
        if in_fence or line.startswith("    ") or line.startswith("\t"):
            continue
        yield number, re.sub(r"`[^`]*`", "", line)


def slug(heading):
    """GitHub's anchor of a heading: lower case, inline markup and punctuation dropped (but '-'
    and '_'), spaces as '-'."""
    text = re.sub(r"<[^>]+>", "", heading).strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path):
    seen = {}
    result = set()
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    in_fence = False
    for line in lines:
        if FENCE_RE.match(line):
            in_fence = not in_fence
            continue
        match = None if in_fence else HEADING_RE.match(line)
        if not match:
            continue
        base = slug(match.group(2))
        count = seen.get(base, 0)
        seen[base] = count + 1
        result.add(base if count == 0 else "%s-%d" % (base, count))
    return result


def broken_links(path):
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    problems = []
    for number, line in strip_code(lines):
        for target in LINK_RE.findall(line):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto: ...
                continue
            file_part, _, fragment = target.partition("#")
            where = "%s:%d: %s" % (os.path.relpath(path, REPO), number, target)
            resolved = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part else path
            if not os.path.exists(resolved):
                problems.append(where + " (no such file)")
                continue
            if not resolved.startswith(REPO + os.sep) and resolved != REPO:
                problems.append(where + " (outside the repository)")
                continue
            if fragment and resolved.endswith(".md") and fragment not in anchors(resolved):
                problems.append(where + " (no heading with the anchor #%s)" % fragment)
    return problems


class DocsLinksTest(unittest.TestCase):
    def test_pages_exist(self):
        self.assertTrue(os.path.isfile(os.path.join(REPO, "README.md")))
        self.assertGreater(len(pages()), 1)

    def test_slug(self):
        self.assertEqual(slug("check_graph: is a built graph sane?"), "check_graph-is-a-built-graph-sane")
        self.assertEqual(slug("Preprocessing SLAM maps (`mrg::preprocessMap`)"),
                         "preprocessing-slam-maps-mrgpreprocessmap")

    def test_every_relative_link_resolves(self):
        problems = []
        for page in pages():
            problems += broken_links(page)
        self.assertEqual(problems, [], "broken links:\n" + "\n".join(problems))

    def test_readme_is_short(self):
        with open(os.path.join(REPO, "README.md"), encoding="utf-8") as f:
            count = len(f.read().splitlines())
        self.assertLess(count, 250, "README.md has %d lines; the reference belongs in docs/" % count)


if __name__ == "__main__":
    unittest.main()
