"""Every relative link and image of README.md, docs/ (the committed report and the studies'
analyses included) resolves, an anchor into a Markdown page included; a broken one is caught."""

import blocks as B
import pytest

PAGES = B.documents()


@pytest.mark.parametrize("page", PAGES, ids=[str(p.relative_to(B.ROOT)) for p in PAGES])
def test_links_resolve(page):
    assert B.broken_links(page) == []


def test_the_report_and_the_studies_are_checked():
    names = {str(p.relative_to(B.ROOT)) for p in PAGES}
    assert {"docs/paper/report/report.md", "docs/studies/barrier-margin/analysis.md", "README.md"} <= names


def test_a_broken_link_or_image_fails(tmp_path):
    (tmp_path / "there.png").write_bytes(b"")
    (tmp_path / "other.md").write_text("# Other page\n\n## 5. A `code_name` here\n\n(label)=\n## Again\n\n## Again\n")
    page = tmp_path / "page.md"
    page.write_text(
        "# Top\n\n[ok](there.png) ![ok](there.png#x) [web](https://example.org/x) [anchor](#top)\n"
        "[sections](other.md#5-a-code_name-here) [label](other.md#label) [twice](other.md#again-1)\n"
        "[gone](missing.md) and ![gone too](img/missing.png)\n"
        "[no such section](other.md#6-a-code_name-here) [nor here](#bottom)\n\n"
        "```text\n[in code](nowhere)\n```\n"
    )
    assert [b.split(": ", 1)[1] for b in B.broken_links(page)] == [
        "missing.md",
        "img/missing.png",
        "other.md#6-a-code_name-here",
        "#bottom",
    ]
