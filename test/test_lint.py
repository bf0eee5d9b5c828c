"""ament's code checks, and the package's layering rules, checked by folder."""

import ast
import pathlib
import re
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parent.parent

PACKAGES = ('pm_muscle_sim', 'pm_muscle_control', 'pm_muscle_ident')
"""The three packages, lowest first: a module imports only from its own package or a lower one."""

FOLDERS = {
    'pm_muscle_sim': ('model', 'interface', 'ros'),
    'pm_muscle_control': ('core', 'files', 'ros'),
    'pm_muscle_ident': ('core', 'files', 'ros', 'session', 'experiments', 'reproduction', 'tool'),
}
"""Each package's folders, lowest first: inside a package, a module imports only from its own
folder or a lower one."""

ROS_FOLDERS = ('ros', 'session')
"""The only folders (in any package) whose modules may import rclpy and the ROS messages."""

ROS_MODULES = ('rclpy', 'rcl_interfaces', 'std_msgs', 'sensor_msgs', 'diagnostic_msgs',
               'rosgraph_msgs', 'std_srvs', 'builtin_interfaces', 'lifecycle_msgs')

MAX_FUNCTION_LINES = 60
MAX_MODULE_LINES = 600
LONG_FUNCTIONS = {'pm_muscle_sim.model.plant._python_run_steps'}
"""The one function allowed over MAX_FUNCTION_LINES: the Python reference of the C steps,
kept line for line beside ``_plant_steps.c``."""


def package_modules():
    """Return {module name: path} of every module of the three packages."""
    modules = {}
    for top in PACKAGES:
        for path in sorted((REPO / top).rglob('*.py')):
            parts = path.relative_to(REPO).with_suffix('').parts
            modules['.'.join(parts[:-1] if parts[-1] == '__init__' else parts)] = path
    return modules


def folder_of(module):
    """Return (package, folder) of ``module``, folder None for a package's ``__init__``."""
    parts = module.split('.')
    if parts[0] not in FOLDERS:
        return None
    if len(parts) == 1:
        return parts[0], None
    return parts[0], parts[1] if parts[1] in FOLDERS[parts[0]] else ''


def rank(module):
    """Return the (package, folder) rank of ``module`` by the two ordering rules."""
    package, folder = folder_of(module)
    return PACKAGES.index(package), FOLDERS[package].index(folder)


def imports_of(path):
    """Return the absolute names that the module at ``path`` imports, anywhere in it."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            names.update(f'{node.module}.{alias.name}' for alias in node.names)
            names.add(node.module)
    return names


def is_ros_folder(module):
    """Whether ``module`` lives in a folder allowed to import ROS."""
    return folder_of(module)[1] in ROS_FOLDERS


def test_flake8_and_pep257():
    # setup.cfg holds ament_flake8's settings; flake8-docstrings runs the pep257 checks.
    result = subprocess.run([sys.executable, '-m', 'flake8'], cwd=REPO, capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr


def test_every_module_lives_in_a_folder_of_its_package():
    strays = [name for name in package_modules() if folder_of(name)[1] == '']
    assert not strays, f'modules outside the folders of FOLDERS: {strays}'


def test_the_packages_and_their_folders_are_ordered():
    problems = []
    for name, path in package_modules().items():
        if folder_of(name)[1] is None:
            continue
        for imported in imports_of(path):
            if imported.split('.')[0] in ROS_MODULES and not is_ros_folder(name):
                problems.append(f'{name} imports {imported}')
            if folder_of(imported) is None or folder_of(imported)[1] in (None, ''):
                continue
            (package, folder), (other, its) = rank(name), rank(imported)
            if other > package:
                problems.append(f'{name} imports {imported}, from a higher package')
            elif other == package and its > folder:
                problems.append(f'{name} imports {imported}, from a higher folder')
    assert not problems, '\n'.join(problems)


def test_the_folders_import_each_other_without_a_cycle():
    # From the real imports, whatever the rules above say: the folder graph is a DAG.
    edges = {}
    for name, path in package_modules().items():
        source = folder_of(name)
        if source[1] is None:
            continue
        for imported in imports_of(path):
            target = folder_of(imported) if imported.startswith('pm_muscle_') else None
            if target and target[1] and target != source:
                edges.setdefault(source, set()).add(target)
    done, active = set(), []

    def visit(node):
        assert node not in active, f'import cycle: {active[active.index(node):] + [node]}'
        if node in done:
            return
        active.append(node)
        for target in edges.get(node, ()):
            visit(target)
        active.pop()
        done.add(node)
    for node in list(edges):
        visit(node)


def test_the_pure_folders_pull_in_no_ros_module():
    # Stricter than the direct imports: nothing they import may bring ROS in either.
    pure = [name for name in package_modules()
            if folder_of(name)[1] is not None and not is_ros_folder(name)
            and rank(name) < rank('pm_muscle_ident.experiments')]
    code = ('import importlib, sys\n'
            f'for name in {pure!r}:\n'
            '    importlib.import_module(name)\n'
            f'ros = sorted(m for m in sys.modules if m.split(".")[0] in {ROS_MODULES!r})\n'
            'assert not ros, ros\n')
    result = subprocess.run([sys.executable, '-c', code], cwd=REPO, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stderr


def test_no_function_and_no_module_is_too_long():
    problems = []
    for name, path in package_modules().items():
        text = path.read_text()
        if len(text.splitlines()) > MAX_MODULE_LINES:
            problems.append(f'{name}: {len(text.splitlines())} lines')
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = node.end_lineno - node.lineno + 1
                if length > MAX_FUNCTION_LINES and f'{name}.{node.name}' not in LONG_FUNCTIONS:
                    problems.append(f'{name}.{node.name}: {length} lines')
    assert not problems, '\n'.join(problems)


def test_no_module_is_named_by_a_string_path():
    # A module started or imported by a string escapes the import checks above.
    problems = []
    names = set(package_modules())
    for name, path in package_modules().items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) \
                    and node.value in names and node.value.count('.') >= 1:
                problems.append(f'{name} names {node.value!r}')
    assert not problems, problems


def test_the_tests_map_has_every_module_and_names_test_files_that_exist():
    # docs/tests.md maps each module to the files that test it (issue 34).
    text = (REPO / 'docs' / 'tests.md').read_text()
    rows = {}
    for line in text.split('## Modules and their tests', 1)[1].split('\n## ', 1)[0].splitlines():
        cells = [cell.strip() for cell in line.strip('|').split('|')]
        if line.startswith('| `') and len(cells) == 2:
            rows[cells[0].strip('`')] = re.findall(r'`(test_\w+\.py)`', cells[1])
    modules = {name for name, path in package_modules().items() if path.name != '__init__.py'}
    assert set(rows) == modules, (sorted(modules - set(rows)), sorted(set(rows) - modules))
    missing = {name: [f for f in files if not (REPO / 'test' / f).is_file()] or None
               for name, files in rows.items() if not files or any(
                   not (REPO / 'test' / f).is_file() for f in files)}
    assert not missing, missing


def test_every_mutant_still_finds_its_line_and_names_test_files_that_exist():
    # scripts/mutants.yaml names pieces of code; a refactor that moves one leaves a mutant
    # that cannot apply (four had gone stale before this test).
    sys.path.insert(0, str(REPO / 'scripts'))
    try:
        from mutation import load_mutants
    finally:
        sys.path.pop(0)
    problems = []
    for mutant in load_mutants():
        found = (REPO / mutant['file']).read_text().count(mutant['find'])
        if found != 1:
            problems.append(f"{mutant['id']}: found {found} times in {mutant['file']}")
        problems += [f"{mutant['id']}: no {test}" for test in mutant['tests']
                     if not (REPO / test).is_file()]
    assert not problems, problems


KEY_READ_FOLDERS = ('pm_muscle_ident/reproduction', 'pm_muscle_ident/tool')
"""The stages, the report and the command line: they read results through typed documents."""


def key_reads(source):
    """Return (line, expression) of each ``x['key']`` read of ``source`` outside from_document."""
    tree = ast.parse(source)
    parsers = {id(node) for function in ast.walk(tree)
               if isinstance(function, ast.FunctionDef) and function.name == 'from_document'
               for node in ast.walk(function)}
    return [(node.lineno, ast.unparse(node)) for node in ast.walk(tree)
            if isinstance(node, ast.Subscript) and isinstance(node.ctx, ast.Load)
            and isinstance(node.slice, ast.Constant) and isinstance(node.slice.value, str)
            and id(node) not in parsers]


def test_results_are_read_through_typed_documents_not_by_key():
    # A file a stage writes and another reads goes through a dataclass with to_document and
    # from_document (reproduction/documents.py and the stages' own); only from_document
    # reads the YAML's keys (issue 34).
    reads = [f'{path.relative_to(REPO)}:{line}: {text}' for folder in KEY_READ_FOLDERS
             for path in sorted((REPO / folder).glob('*.py'))
             for line, text in key_reads(path.read_text())]
    assert not reads, '\n'.join(reads)


def test_a_read_by_key_is_found_and_one_in_from_document_is_not():
    source = ('class A:\n    @classmethod\n    def from_document(cls, d):\n'
              "        return cls(d['x'])\n\n\ndef f(design):\n    design['b'] = 1\n"
              "    return design['b_max'], design[0]\n")
    assert key_reads(source) == [(9, "design['b_max']")]


HEAVY_MODULES = ('control', 'matplotlib', 'scipy.signal', 'scipy.stats', 'rosbags')
"""What the command line's help, ``pm-muscle fit`` and the nodes' start-up must not wait for."""
LIGHT_MODULES = {
    # module: the heavy ones it may import (none: rosbags too comes where a bag is read or
    # written, so the recorder, which journals its records, starts without it)
    'pm_muscle_ident.tool.cli': (),
    # pm-muscle fit: the bag, the fit, its checks and the models file (issue 33)
    'pm_muscle_ident.reproduction.fitting': (),
    'pm_muscle_ident.tool.fit_report': (),
    'pm_muscle_ident.files.models_file': (),
    'pm_muscle_ident.files.recorded_disturbances': (),
    'pm_muscle_ident.core.model_choices': (),
    'pm_muscle_ident.tool.arguments': (),
    'pm_muscle_ident.tool.twin_command': (),
    'pm_muscle_sim.ros.simulator_node': (),
    'pm_muscle_control.ros.controller_node': (),
    'pm_muscle_ident.ros.recorder_node': (),
    'pm_muscle_sim.model.plant': (),
    'pm_muscle_control.core.laws': (),
}


@pytest.mark.parametrize('module', sorted(LIGHT_MODULES))
def test_the_command_line_and_the_nodes_import_the_numerics_on_demand(module):
    # `pm-muscle --help` in 0.2 s, not the 2.5 s of python-control's import, and
    # `pm-muscle fit` of a lab's bag in 0.6 s, not 2 s (issue 33).
    script = (f'import sys\nimport {module}\n'
              f'print(" ".join(m for m in {HEAVY_MODULES!r} if m in sys.modules))')
    done = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert set(done.stdout.split()) <= set(LIGHT_MODULES[module])


NUMERICS_USERS = {
    # module: the heavy modules it imports when it is imported (python-control brings
    # matplotlib, scipy.signal and scipy.stats with it)
    **dict.fromkeys((
        'pm_muscle_control.core.lti', 'pm_muscle_control.core.robust',
        'pm_muscle_ident.core.calibration', 'pm_muscle_ident.reproduction.figures',
        'pm_muscle_ident.tool.fit_figures', 'pm_muscle_ident.reproduction.guarantee',
        'pm_muscle_ident.reproduction.paper_sections', 'pm_muscle_ident.reproduction.pipeline',
        'pm_muscle_ident.reproduction.report', 'pm_muscle_ident.reproduction.reproduce',
        'pm_muscle_ident.reproduction.robustness_map', 'pm_muscle_ident.reproduction.sweep',
        'pm_muscle_ident.reproduction.sweep_sections',
        'pm_muscle_ident.reproduction.twin_checks',
        'pm_muscle_ident.reproduction.twin_sections'), ('control',)),
}
"""The modules allowed to import :data:`HEAVY_MODULES` at their import; no other may."""
_BROUGHT_BY = {'control': ('matplotlib', 'scipy.signal', 'scipy.stats')}


def _module_level_imports(path):
    """Return the names the module at ``path`` imports when it is imported (not in functions)."""
    names = set()

    def visit(statements):
        for node in statements:
            if isinstance(node, ast.Import):
                names.update(alias.name for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                names.update(f'{node.module}.{alias.name}' for alias in node.names)
                names.add(node.module)
            elif isinstance(node, (ast.If, ast.Try, ast.With, ast.ClassDef)):
                # What only a type checker reads (``if TYPE_CHECKING:``) is never imported.
                checking = isinstance(node, ast.If) and ast.unparse(node.test).endswith(
                    'TYPE_CHECKING')
                for field in ('orelse',) if checking else ('body', 'orelse', 'finalbody',
                                                           'handlers'):
                    for child in getattr(node, field, ()):
                        visit(child.body if isinstance(child, ast.ExceptHandler) else [child])
    visit(ast.parse(path.read_text()).body)
    return names


def test_no_module_imports_the_numerics_before_it_uses_them():
    # Static and for every module, beside the fresh interpreters above for the entry points:
    # a module's import, through the package modules it imports, pulls in a heavy module
    # only where NUMERICS_USERS allows it (issue 33).
    modules = package_modules()
    direct = {name: _module_level_imports(path) for name, path in modules.items()}
    pulled = {}

    def heavy(name, active=()):
        if name not in pulled:
            found = {h for h in HEAVY_MODULES for i in direct[name]
                     if i == h or i.startswith(h + '.')}
            for imported in direct[name]:
                for candidate in (imported, imported.rsplit('.', 1)[0]):
                    if candidate in modules and candidate != name and candidate not in active:
                        found |= heavy(candidate, active + (name,))
                        break
            pulled[name] = found
        return pulled[name]
    problems = []
    for name in modules:
        allowed = set(NUMERICS_USERS.get(name, ()))
        allowed |= {b for a in allowed for b in _BROUGHT_BY.get(a, ())}
        if heavy(name) - allowed:
            problems.append(f'{name} imports {sorted(heavy(name) - allowed)} when imported')
        elif name in NUMERICS_USERS and not heavy(name) & set(NUMERICS_USERS[name]):
            problems.append(f'{name} is listed in NUMERICS_USERS but imports none of them')
    assert not problems, '\n'.join(problems)


def test_the_command_lines_help_waits_for_no_numerics_at_all():
    # pm-muscle --help in a blink: not even numpy (formatting once imported it, 0.15 s).
    script = ('import sys\nimport pm_muscle_ident.tool.cli\n'
              'print("numpy" in sys.modules)')
    done = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == 'False'


def test_the_command_lines_law_names_are_the_laws():
    from pm_muscle_control.core.laws import LAW_NAMES
    from pm_muscle_ident.tool.cli import LAW_NAMES as COMMAND_LINE_LAW_NAMES
    assert COMMAND_LINE_LAW_NAMES == LAW_NAMES


STRICT_FOLDERS = ('model', 'interface', 'core', 'files')
"""The pure cores' folders, which mypy checks strictly (setup.cfg)."""


def test_mypy_passes_and_is_strict_on_every_pure_folder():
    # The strict section of setup.cfg names every pure folder there is, so that a new one
    # cannot slip out of it; mypy runs without its cache, which a change of the sections
    # would leave reporting what they no longer say.
    import configparser
    config = configparser.ConfigParser()
    config.read(REPO / 'setup.cfg')
    strict = [name for name in config.sections() if name.startswith('mypy-')
              and config[name].getboolean('disallow_untyped_defs', False)]
    assert len(strict) == 1, strict
    expected = {f'{package}.{folder}.*' for package, folders in FOLDERS.items()
                for folder in folders if folder in STRICT_FOLDERS}
    assert set(strict[0].removeprefix('mypy-').split(',')) == expected
    result = subprocess.run([sys.executable, '-m', 'mypy', '--no-incremental'], cwd=REPO,
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
