"""Network isolation for every ROS process this package starts (tests, demos, benchmarks, CI).

Each run claims a ROS domain ID of its own, held by a lock file for as long as the run lives,
so that parallel runs on one machine never see each other, and restricts DDS discovery to the
loopback interface (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``): without it Fast DDS would
multicast its discovery on the machine's network.  Unless the user has a Fast DDS profile of
their own, the processes also get ``fastdds_discovery.xml``, which only makes discovery prompt
(more, closer initial announcements): nodes started together otherwise often meet seconds late.
"""

import fcntl
import os
import random
import stat
import tempfile
from typing import Collection, Mapping, MutableMapping, Optional

LOCK_DIRECTORY = os.path.join(tempfile.gettempdir(), 'pm_muscle-ros-domains')
DOMAIN_IDS = range(100, 231)
"""Domain IDs handed out; 0-99 are left to the user's own systems (232 is Fast DDS's max)."""

_REMOVED = ('ROS_LOCALHOST_ONLY', 'ROS_STATIC_PEERS')
DISCOVERY_PROFILE = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                 'fastdds_discovery.xml')
_PROFILE_VARIABLE = 'FASTRTPS_DEFAULT_PROFILES_FILE'   # Fast DDS 2.x, as in Jazzy
_PROFILE_VARIABLES = (_PROFILE_VARIABLE, 'FASTDDS_DEFAULT_PROFILES_FILE')   # and 3.x


class DomainClaim:
    """A ROS domain ID held for this process until :meth:`release` (or exit)."""

    def __init__(self, domain_id, lock_file):
        """Hold ``domain_id`` through the open, locked ``lock_file``."""
        self.domain_id = domain_id
        self._lock_file = lock_file

    def release(self) -> None:
        """Give the domain ID back."""
        if self._lock_file is not None:
            self._lock_file.close()
            self._lock_file = None

    def environment(self, base: Optional[Mapping[str, str]] = None) -> dict[str, str]:
        """Return a copy of ``base`` (default: os.environ) isolated to this domain."""
        return isolated_environment(self.domain_id, base)

    def __enter__(self):
        """Return the claim."""
        return self

    def __exit__(self, *exc):
        """Release the claim."""
        self.release()


def user_domain(env: Optional[Mapping[str, str]] = None) -> Optional[int]:
    """Return the ``ROS_DOMAIN_ID`` the user set (default: in os.environ), or None.

    A run started with ``ROS_DOMAIN_ID`` set runs on that domain, as any ROS program would:
    the user chose it (to watch the run, say).  Raises ValueError for a value that is not a
    domain ID.
    """
    text = (os.environ if env is None else env).get('ROS_DOMAIN_ID', '').strip()
    if not text:
        return None
    if not text.isdigit() or not 0 <= int(text) <= 232:
        raise ValueError(f'ROS_DOMAIN_ID must be an integer in 0-232, got {text!r}')
    return int(text)


def side_by_side(requested: Optional[int]) -> int:
    """Return how many runs may go side by side, each on a claimed domain of its own.

    ``requested`` (``None``: one per core), or 1 on the user's ``ROS_DOMAIN_ID``: runs would
    share that one domain and take each other's messages.
    """
    if user_domain() is not None:
        return 1
    return max(1, requested if requested is not None else os.cpu_count() or 1)


def claim_domain_id(seed: Optional[int] = None, skip: Collection[int] = ()) -> DomainClaim:
    """Claim a free domain ID from :data:`DOMAIN_IDS` (less ``skip``); RuntimeError if none is.

    The lock files are shared by every user of the machine (domains are), in a folder of
    mode 1777 like /tmp's; they are opened read-only, never following a link and never
    written, so a link planted there by another user changes nothing of theirs: its domain
    is taken as claimed.
    """
    folder = _lock_folder()
    try:
        candidates = [d for d in DOMAIN_IDS if d not in set(skip)]
        random.Random(seed).shuffle(candidates)
        for domain_id in candidates:
            try:
                descriptor = os.open(f'{domain_id}.lock', _LOCK_FLAGS, 0o644, dir_fd=folder)
            except OSError:             # a link, or a file this user may not read
                continue
            lock_file = os.fdopen(descriptor, 'rb')
            try:
                fcntl.flock(lock_file, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                lock_file.close()
                continue
            return DomainClaim(domain_id, lock_file)
    finally:
        os.close(folder)
    raise RuntimeError(f'no free ROS domain ID in {DOMAIN_IDS.start}-{DOMAIN_IDS.stop - 1}')


_LOCK_FLAGS = os.O_RDONLY | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC


def _lock_folder():
    """Return a descriptor of :data:`LOCK_DIRECTORY`, made if missing; refuse a link to it.

    It must be a directory of this user's or root's, or one with the sticky bit (which keeps
    other users from replacing the files in it).
    """
    try:
        os.mkdir(LOCK_DIRECTORY, 0o700)
        os.chmod(LOCK_DIRECTORY, 0o1777)
    except FileExistsError:
        pass
    try:
        folder = os.open(LOCK_DIRECTORY, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW |
                         os.O_CLOEXEC)
    except OSError as error:
        raise RuntimeError(f'{LOCK_DIRECTORY}: not a folder for domain locks ({error.strerror}'
                           '): remove it') from None
    info = os.fstat(folder)
    if info.st_uid not in (os.getuid(), 0) and not info.st_mode & stat.S_ISVTX:
        os.close(folder)
        raise RuntimeError(f'{LOCK_DIRECTORY} belongs to another user and is not sticky: '
                           'remove it')
    return folder


def isolated_environment(domain_id: int,
                         base: Optional[Mapping[str, str]] = None) -> dict[str, str]:
    """Return a copy of ``base`` (default: os.environ) with loopback-only discovery."""
    env = dict(os.environ if base is None else base)
    for name in _REMOVED:
        env.pop(name, None)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env['ROS_DOMAIN_ID'] = str(domain_id)
    use_discovery_profile(env)
    return env


def use_discovery_profile(env: Optional[MutableMapping[str, str]] = None
                          ) -> MutableMapping[str, str]:
    """Point ``env`` (default: os.environ) at :data:`DISCOVERY_PROFILE` unless it has a profile.

    Fast DDS reads the variable once per process, before the first participant, so a process
    that starts nodes itself calls this before it imports rclpy.
    """
    env = os.environ if env is None else env
    if not any(env.get(name) for name in _PROFILE_VARIABLES) and \
            os.path.isfile(DISCOVERY_PROFILE):
        env[_PROFILE_VARIABLE] = DISCOVERY_PROFILE
    return env


def isolate_this_process(claim: DomainClaim) -> dict[str, Optional[str]]:
    """Apply ``claim``'s isolation to os.environ; call it before ``rclpy.init``.

    rcl reads the discovery range and the domain ID when a context is initialized, so a
    context created afterwards in this process, with or without ``domain_id``, is isolated.
    Returns the variables it replaced, for :func:`restore_environment`.
    """
    isolated = claim.environment()
    names = _REMOVED + ('ROS_AUTOMATIC_DISCOVERY_RANGE', 'ROS_DOMAIN_ID')
    saved = {name: os.environ.get(name) for name in names}
    for name in _REMOVED:
        os.environ.pop(name, None)
    os.environ.update({name: isolated[name]
                       for name in ('ROS_AUTOMATIC_DISCOVERY_RANGE', 'ROS_DOMAIN_ID')})
    return saved


def restore_environment(saved: Mapping[str, Optional[str]]) -> None:
    """Put back the variables that :func:`isolate_this_process` replaced."""
    for name, value in saved.items():
        if value is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = value
