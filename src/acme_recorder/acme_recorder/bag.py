"""A rosbag2 directory with MCAP storage, written with the ``mcap`` library (no rosbag2 needed).

Layout as ``ros2 bag record -s mcap`` writes it: ``<dir>/<dir name>_0.mcap`` (profile ``ros2``,
one ``ros2msg`` schema per type, ``cdr`` channels carrying ``offered_qos_profiles`` and
``topic_type_hash``) and ``<dir>/metadata.yaml`` (rosbag2 metadata version 9). Messages are the
CDR bytes exactly as received. ``metadata.yaml`` is written at open and rewritten at every
:meth:`BagWriter.flush` and at close, so a recorder killed mid-job leaves a bag whose metadata
covers what was flushed (MCAP readers recover the chunks written before the kill).
"""
from pathlib import Path

import yaml
from mcap.writer import CompressionType, Writer

from .definitions import message_definition, type_hash

__all__ = ['BagWriter', 'qos_profile_dict']

_INFINITE = {'sec': 9223372036, 'nsec': 854775807}


def qos_profile_dict(reliable=True, transient_local=False, depth=10):
    """A QoS profile in rosbag2's metadata form."""
    return {'history': 'keep_last', 'depth': depth, 'reliability': 'reliable' if reliable else 'best_effort',
            'durability': 'transient_local' if transient_local else 'volatile', 'deadline': dict(_INFINITE),
            'lifespan': dict(_INFINITE), 'liveliness': 'automatic', 'liveliness_lease_duration': dict(_INFINITE),
            'avoid_ros_namespace_conventions': False}


class BagWriter:
    """Write one rosbag2 directory (refuses an existing one: nothing recorded is overwritten).

    Parameters
    ----------
    directory : path
    custom_data : dict of str, optional
        Goes to ``custom_data`` of metadata.yaml (e.g. the job id).
    """

    def __init__(self, directory, custom_data=None):
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=False)
        self.path = self.directory / f'{self.directory.name}_0.mcap'
        self.custom_data = {str(k): str(v) for k, v in (custom_data or {}).items()}
        self._stream = open(self.path, 'wb')
        self._writer = Writer(self._stream, compression=CompressionType.ZSTD, chunk_size=256 * 1024)
        self._writer.start(profile='ros2', library='acme_recorder (mcap python)')
        self._schemas = {}
        self._topics = {}          # name -> dict(channel, type, qos, count)
        self._first_ns = self._last_ns = None
        self.message_count = 0
        self.closed = False
        self._write_metadata()

    def add_topic(self, name, type_name, qos_profiles=None):
        """Register a topic (once) of ``pkg/msg/Type``; raises DefinitionNotFoundError for an unknown type."""
        if name in self._topics:
            return
        if type_name not in self._schemas:
            self._schemas[type_name] = self._writer.register_schema(
                name=type_name, encoding='ros2msg', data=message_definition(type_name).encode())
        profiles = list(qos_profiles or [qos_profile_dict()])
        channel = self._writer.register_channel(
            topic=name, message_encoding='cdr', schema_id=self._schemas[type_name],
            metadata={'offered_qos_profiles': yaml.safe_dump(profiles, sort_keys=False),
                      'topic_type_hash': type_hash(type_name)})
        self._topics[name] = {'channel': channel, 'type': type_name, 'qos': profiles, 'count': 0}

    def write(self, topic, data, log_time_ns):
        """Append one serialised (CDR) message of a registered topic."""
        entry = self._topics[topic]
        entry['count'] += 1
        log_time_ns = int(log_time_ns)
        self._writer.add_message(channel_id=entry['channel'], log_time=log_time_ns, data=bytes(data),
                                 publish_time=log_time_ns, sequence=entry['count'])
        self.message_count += 1
        self._first_ns = log_time_ns if self._first_ns is None else min(self._first_ns, log_time_ns)
        self._last_ns = log_time_ns if self._last_ns is None else max(self._last_ns, log_time_ns)

    def flush(self):
        """Rewrite metadata.yaml for what has been written so far."""
        self._stream.flush()
        self._write_metadata()

    def close(self, name=None):
        """Finish the MCAP file (summary, index) and write the final metadata.yaml.

        ``name``: rename the bag (its directory and MCAP file) unless a bag of that name exists.
        """
        if self.closed:
            return
        self._writer.finish()
        self._stream.close()
        self.closed = True
        target = self.directory.with_name(name) if name else None
        if target is not None and not target.exists():
            self.directory = self.directory.rename(target)
            self.path = self.directory.joinpath(self.path.name).rename(self.directory / f'{name}_0.mcap')
        self._write_metadata()

    def _write_metadata(self):
        start = self._first_ns or 0
        duration = (self._last_ns - self._first_ns) if self._first_ns is not None else 0
        topics = [{'topic_metadata': {'name': name, 'type': t['type'], 'serialization_format': 'cdr',
                                      'offered_qos_profiles': t['qos'], 'type_description_hash': type_hash(t['type'])},
                   'message_count': t['count']} for name, t in self._topics.items()]
        info = {'version': 9, 'storage_identifier': 'mcap', 'duration': {'nanoseconds': duration},
                'starting_time': {'nanoseconds_since_epoch': start}, 'message_count': self.message_count,
                'topics_with_message_count': topics, 'compression_format': '', 'compression_mode': '',
                'relative_file_paths': [self.path.name],
                'files': [{'path': self.path.name, 'starting_time': {'nanoseconds_since_epoch': start},
                           'duration': {'nanoseconds': duration}, 'message_count': self.message_count}],
                'custom_data': self.custom_data, 'ros_distro': 'jazzy'}
        temporary = self.directory / 'metadata.yaml.tmp'
        temporary.write_text(yaml.safe_dump({'rosbag2_bagfile_information': info}, sort_keys=False))
        temporary.replace(self.directory / 'metadata.yaml')
