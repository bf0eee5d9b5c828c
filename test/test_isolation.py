"""Isolation of every ROS process the package starts: loopback, own domain, prompt discovery."""

import os
import xml.etree.ElementTree as ElementTree

import pytest

from pm_muscle_ident.session import isolation


def test_environment_is_loopback_only_on_the_claimed_domain():
    env = isolation.isolated_environment(123, {'ROS_LOCALHOST_ONLY': '1',
                                               'ROS_STATIC_PEERS': '10.0.0.1', 'PATH': '/bin'})
    assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert env['ROS_DOMAIN_ID'] == '123'
    assert 'ROS_LOCALHOST_ONLY' not in env and 'ROS_STATIC_PEERS' not in env
    assert env['PATH'] == '/bin'


def test_discovery_profile_is_given_unless_the_user_has_one():
    env = isolation.isolated_environment(123, {})
    assert env['FASTRTPS_DEFAULT_PROFILES_FILE'] == isolation.DISCOVERY_PROFILE
    for variable in ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE'):
        own = isolation.isolated_environment(123, {variable: '/home/me/dds.xml'})
        assert own[variable] == '/home/me/dds.xml'
        assert isolation.DISCOVERY_PROFILE not in own.values()


def test_discovery_profile_touches_discovery_timing_only():
    root = ElementTree.parse(isolation.DISCOVERY_PROFILE).getroot()
    namespace = {'dds': 'http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles'}
    participant = root.find('dds:participant', namespace)
    assert participant.get('is_default_profile') == 'true'
    # no transports, locators or peers: the loopback restriction is ROS's, unchanged
    tags = {element.tag.split('}')[1] for element in participant.iter()}
    assert not tags & {'userTransports', 'useBuiltinTransports', 'initialPeersList',
                       'metatrafficUnicastLocatorList', 'defaultUnicastLocatorList'}
    assert 'initialAnnouncements' in tags and 'leaseAnnouncement' in tags


def test_a_claimed_domain_is_exclusive_until_released(tmp_path, monkeypatch):
    monkeypatch.setattr(isolation, 'LOCK_DIRECTORY', str(tmp_path))
    monkeypatch.setattr(isolation, 'DOMAIN_IDS', range(150, 152))
    first, second = isolation.claim_domain_id(), isolation.claim_domain_id()
    assert {first.domain_id, second.domain_id} == {150, 151}
    with pytest.raises(RuntimeError, match='no free ROS domain ID in 150-151'):
        isolation.claim_domain_id()
    first.release()
    with isolation.claim_domain_id() as again:
        assert again.domain_id == first.domain_id
    # Released by the context manager: free again, and the other one is still held.
    assert isolation.claim_domain_id().domain_id == first.domain_id
    second.release()


def test_a_link_planted_among_the_lock_files_changes_nothing_it_points_at(
        tmp_path, monkeypatch):
    # Another local user's link in the shared folder: its domain is skipped, and the file
    # it points at is neither truncated nor written.
    folder = tmp_path / 'locks'
    monkeypatch.setattr(isolation, 'LOCK_DIRECTORY', str(folder))
    monkeypatch.setattr(isolation, 'DOMAIN_IDS', range(150, 152))
    folder.mkdir()
    victim = tmp_path / 'their_notes.txt'
    victim.write_text('keep me')
    (folder / '150.lock').symlink_to(victim)
    claim = isolation.claim_domain_id()
    assert claim.domain_id == 151
    with pytest.raises(RuntimeError, match='no free ROS domain ID'):
        isolation.claim_domain_id()
    assert victim.read_text() == 'keep me'
    claim.release()
    # A link in place of the folder itself is refused, not followed.
    (tmp_path / 'elsewhere').mkdir()
    link = tmp_path / 'linked'
    link.symlink_to(tmp_path / 'elsewhere')
    monkeypatch.setattr(isolation, 'LOCK_DIRECTORY', str(link))
    with pytest.raises(RuntimeError, match='not a folder for domain locks'):
        isolation.claim_domain_id()
    assert not list((tmp_path / 'elsewhere').iterdir())


def test_the_lock_folder_is_made_sticky_and_writable_by_every_user(tmp_path, monkeypatch):
    folder = tmp_path / 'new'
    monkeypatch.setattr(isolation, 'LOCK_DIRECTORY', str(folder))
    with isolation.claim_domain_id():
        assert folder.stat().st_mode & 0o7777 == 0o1777
        (lock,) = folder.iterdir()
        assert lock.stat().st_size == 0


def test_a_session_restores_the_environment_it_isolated(monkeypatch):
    from pm_muscle_ident.session.ros_session import RosSession
    monkeypatch.setenv('ROS_DOMAIN_ID', '7')
    with RosSession() as session:
        assert os.environ['ROS_DOMAIN_ID'] == str(session.claim.domain_id)
        assert os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert os.environ['ROS_DOMAIN_ID'] == '7'


def test_the_users_domain_is_respected(monkeypatch):
    from pm_muscle_ident.session.ros_session import domain_for_run
    for text, domain in (('7', 7), ('0', 0), ('232', 232), (' 12 ', 12)):
        monkeypatch.setenv('ROS_DOMAIN_ID', text)
        assert domain_for_run().domain_id == domain
    for text in ('seven', '233', '-1', '1.5'):
        monkeypatch.setenv('ROS_DOMAIN_ID', text)
        with pytest.raises(ValueError, match='ROS_DOMAIN_ID must be an integer in 0-232'):
            domain_for_run()


def test_a_domain_with_another_system_on_it_is_skipped(tmp_path, monkeypatch):
    import rclpy
    from pm_muscle_ident.session.ros_session import domain_for_run
    monkeypatch.setattr(isolation, 'LOCK_DIRECTORY', str(tmp_path))
    monkeypatch.setattr(isolation, 'DOMAIN_IDS', range(201, 203))
    monkeypatch.delenv('ROS_DOMAIN_ID')
    # The candidates in their order, 201 first, every time: the busy one is always met.
    monkeypatch.setattr(isolation.random.Random, 'shuffle', lambda self, items: None)
    # Someone else's ROS system on 201 (loopback discovery, as every process here).
    context = rclpy.Context()
    rclpy.init(args=[], context=context, domain_id=201)
    try:
        node = rclpy.create_node('someone_elses_node', context=context)
        claim = domain_for_run()
        assert claim.domain_id == 202
        claim.release()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)


def test_a_record_of_another_system_is_refused():
    from pm_muscle_ident.experiments.valve_step import check_lockstep_record
    check_lockstep_record([0.0, 0.01, 0.02], 0.01, 150)
    with pytest.raises(RuntimeError, match='another ROS system on domain 150'):
        check_lockstep_record([1.7e9, 1.7e9 + 0.01], 0.01, 150)
    with pytest.raises(RuntimeError, match='not one lockstep run'):
        check_lockstep_record([0.0, 0.01, 0.03], 0.01, 150)
