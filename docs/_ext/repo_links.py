"""``{repo}`path``` and ``{repo}`title <path>```: a link to a file or folder of the repository.

The target must exist in the checkout (else a warning, which the strict build turns into an
error), so a moved or deleted file cannot leave a stale link behind. With ``repo_url`` set in
conf.py (environment variable ``DOCS_REPO_URL``) the link goes to ``<repo_url>/<path>``;
without it, to the path relative to the built page, so a site built in ``docs/_build/html``
links straight into the working tree.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from docutils import nodes
from sphinx.util import logging

logger = logging.getLogger(__name__)
ROOT = Path(__file__).resolve().parents[2]
_TITLED = re.compile(r"^(.*?)\s*<([^<>]+)>$", re.S)


def split_target(text: str) -> tuple[str, str]:
    """(title, path) of a role's text: ``title <path>`` or a bare ``path``."""
    m = _TITLED.match(text.strip())
    if m:
        return m.group(1).strip(), m.group(2).strip()
    return text.strip(), text.strip()


def repo_role(name, rawtext, text, lineno, inliner, options=None, content=None):
    title, path = split_target(text)
    env = inliner.document.settings.env
    clean = path.split("#", 1)[0].rstrip("/")
    if not (ROOT / clean).exists():
        logger.warning(
            "repo link to %r: no such file or folder in the repository",
            path,
            location=(env.docname, lineno),
        )
    base = env.config.repo_url.rstrip("/")
    if base:
        uri = f"{base}/{path}"
    else:
        page_dir = Path(env.app.outdir) / os.path.dirname(env.docname)
        uri = os.path.relpath(ROOT / clean, page_dir).replace(os.sep, "/")
        if path.endswith("/"):
            uri += "/"
    ref = nodes.reference(rawtext, "", refuri=uri, classes=["repo-link"])
    ref += nodes.literal(title, title)
    return [ref], []


def setup(app):
    app.add_config_value("repo_url", "", "env")
    app.add_role("repo", repo_role)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
