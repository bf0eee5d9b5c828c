"""The README against the tree: its Layout table, its links, every page of docs/ linked."""

import pathlib
import re

REPO = pathlib.Path(__file__).resolve().parent.parent
README = (REPO / 'README.md').read_text()
PACKAGES = ('pm_muscle_sim', 'pm_muscle_control', 'pm_muscle_ident')


def layout_rows():
    """Return {folder: the modules the Layout table names in it} from the README."""
    section = README.split('## Layout', 1)[1].split('\n## ', 1)[0]
    rows = {}
    for line in section.splitlines():
        match = re.match(r'\| `(pm_muscle_\w+/\w+)/` \| (.*?) \| [^|]* \|$', line)
        if match:
            rows[match.group(1)] = set(re.findall(r'`(\w+)`', match.group(2)))
    return rows


def test_the_layout_table_lists_every_folder_of_the_packages_and_nothing_else():
    folders = {f'{package}/{path.name}' for package in PACKAGES
               for path in (REPO / package).iterdir()
               if path.is_dir() and (path / '__init__.py').is_file()}
    assert set(layout_rows()) == folders


def test_every_module_the_layout_table_names_is_in_its_folder():
    missing = []
    for folder, names in layout_rows().items():
        modules = {path.stem for path in (REPO / folder).glob('*.py')}
        modules |= {path.name for path in (REPO / folder).iterdir() if path.is_dir()}
        modules |= {path.stem.split('.')[0] for path in (REPO / folder).glob('*.c')}
        missing += [f'{folder}/{name}' for name in names
                    if name.islower() and name not in modules and '_' + name not in modules
                    and not _is_named_inside(folder, name)]
    assert not missing, missing


def _is_named_inside(folder, name):
    # A function or class the table names beside its module (`law_from_spec`, `RosSession`).
    return any(re.search(rf'^(def|class) {name}\b', path.read_text(), re.MULTILINE)
               for path in (REPO / folder).glob('*.py'))


def test_every_module_of_the_packages_is_named_in_the_layout_table():
    rows = layout_rows()
    unnamed = [f'{folder}/{path.stem}' for folder, names in rows.items()
               for path in (REPO / folder).glob('*.py')
               if path.stem != '__init__' and path.stem.lstrip('_') not in names]
    assert not unnamed, unnamed


def test_every_page_of_docs_is_linked_from_the_readme_and_every_link_resolves():
    links = re.findall(r'\]\(([^)\s#]+)(?:#[^)]*)?\)', README)
    broken = [link for link in links if not link.startswith('http')
              and not (REPO / link).exists()]
    assert not broken, broken
    pages = {str(path.relative_to(REPO)) for path in (REPO / 'docs').rglob('*.md')
             if path.name != 'README.md'}
    assert pages <= set(links), sorted(pages - set(links))


def test_the_docs_link_only_to_what_exists():
    broken = []
    for page in (REPO / 'docs').rglob('*.md'):
        for link in re.findall(r'\]\(([^)\s#]+)(?:#[^)]*)?\)', page.read_text()):
            if not link.startswith('http') and not (page.parent / link).exists():
                broken.append(f'{page.relative_to(REPO)}: {link}')
    assert not broken, broken


def test_the_parameter_tables_of_the_docs_are_the_nodes():
    # The pages' tables are written from the nodes' ParameterSpec tables: a parameter added,
    # renamed or given another default, range or description shows here first.
    import importlib.util
    spec = importlib.util.spec_from_file_location(
        'parameter_tables', REPO / 'scripts' / 'parameter_tables.py')
    tables = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tables)
    for executable, (page, rows) in tables.PAGES.items():
        text = (REPO / page).read_text()
        assert tables.rewritten(text, executable, rows) == text, \
            f'{page}: its parameter table differs from the code; run scripts/parameter_tables.py'


def test_the_readme_and_the_docs_link_nothing_outside_the_repository():
    # A user who clones the repository finds every page a link names (issue 34).
    outside = []
    for page in [REPO / 'README.md', *(REPO / 'docs').rglob('*.md')]:
        for link in re.findall(r'\]\(([^)\s#]+)(?:#[^)]*)?\)', page.read_text()):
            if link.startswith('http'):
                continue
            if REPO not in (page.parent / link).resolve().parents:
                outside.append(f'{page.relative_to(REPO)}: {link}')
    assert not outside, outside
