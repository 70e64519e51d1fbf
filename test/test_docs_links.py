"""Every link in the project's Markdown leads somewhere: a file that exists, a heading that
exists (GitHub's anchors)."""
import glob
import os
import re

import pytest

from ros_harness import WORKSPACE

PAGES = sorted({os.path.relpath(p, WORKSPACE) for pattern in (
    'README.md', 'docs/**/*.md', 'config/**/README.md', 'src/*/README.md')
    for p in glob.glob(os.path.join(WORKSPACE, pattern), recursive=True)})
LINK = re.compile(r'\]\(([^)\s]+)\)')
HEADING = re.compile(r'^#{1,6}\s+(.+?)\s*$', re.M)
FENCE = re.compile(r'^```.*?^```', re.M | re.S)


def anchor(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r'[^\w\- ]', '', heading.strip().lower()).replace(' ', '-')


def test_anchor_follows_github():
    assert anchor('The simulator: `husky_sim`') == 'the-simulator-husky_sim'
    assert anchor('Faults, restarts and time') == 'faults-restarts-and-time'


@pytest.mark.parametrize('page', PAGES)
def test_links_resolve(page):
    path = os.path.join(WORKSPACE, page)
    with open(path, encoding='utf-8') as handle:
        text = FENCE.sub('', handle.read())
    anchors = {anchor(h) for h in HEADING.findall(text)}
    broken = []
    for target in LINK.findall(text):
        if re.match(r'[a-z]+:', target):
            continue
        file, _, fragment = target.partition('#')
        if file and not os.path.exists(os.path.join(os.path.dirname(path), file)):
            broken.append(target)
        elif not file and fragment not in anchors:
            broken.append(target)
    assert not broken, f'{page}: links that lead nowhere: {broken}'
