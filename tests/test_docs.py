"""The docs agree with the figures' JSON: every page of docs/ and the README
is what its template renders from figures/*.json and the decks now (a
number in the docs that disagrees with its JSON fails here), and rendering
twice gives the same pages."""
from workflow import docs


def test_docs_agree_with_the_json():
    assert docs.main(["--check", "--no-notebooks"]) == 0


def test_rendering_is_idempotent():
    assert docs.rendered() == docs.rendered()


def test_readme_is_short():
    readme = docs.REPO / "README.md"
    assert len(readme.read_text().splitlines()) <= 150


def test_no_result_is_typed_into_a_template():
    """A template quotes results through the JSON, never as digits of its
    own: outside {{ }} a template may hold no number with a decimal point
    (inputs such as e = 0.95 are rendered from the decks too)."""
    import re
    for tpl in docs.TEMPLATES.glob("*.md.j2"):
        # commands in indented code blocks are examples of input, not results
        prose = "\n".join(line for line in tpl.read_text().splitlines()
                           if not line.startswith("    "))
        text = re.sub(r"\{\{.*?\}\}|\{%.*?%\}|\{#.*?#\}|`[^`]*`|\([^)]*\.png\)", "",
                      prose, flags=re.S)
        typed = re.findall(r"(?<![\w.])\d+\.\d+", text)
        assert not typed, f"{tpl.name}: numbers typed in: {typed[:5]}"
