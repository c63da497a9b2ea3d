#!/usr/bin/env python3
"""An independent check of a dvpf_bag bag against rosbag2's sqlite3 layout (ROS 2 Humble),
written from rosbag2's documented schema, using only Python's sqlite3 and PyYAML:

  metadata.yaml: rosbag2_bagfile_information, version 5, storage sqlite3, the keys Humble's
  reader requires, offered_qos_profiles a YAML string of QoS maps; every relative file path a
  database with schema version 3, the tables schema / metadata / topics (with
  offered_qos_profiles) / messages (topic_id, timestamp, data) and the timestamp index, plus
  message_definitions; the counts and times of metadata.yaml equal the files' contents; every
  message's data starts with a CDR encapsulation header.

  check_rosbag2_layout.py BAG_DIR [--expect-topic NAME=COUNT ...]   prints OK or the problems
"""
import os
import sqlite3
import sys

import yaml


def fail(problems):
    for p in problems:
        print("PROBLEM:", p)
    sys.exit(1)


def columns(db, table):
    return [r[1] for r in db.execute(f"PRAGMA table_info({table})")]


def main():
    bag = sys.argv[1]
    expect = {}
    args = sys.argv[2:]
    while args:
        if args[0] == "--expect-topic":
            name, count = args[1].rsplit("=", 1)
            expect[name] = int(count)
            args = args[2:]
        else:
            fail([f"unknown argument {args[0]}"])
    problems = []
    with open(os.path.join(bag, "metadata.yaml")) as f:
        meta = yaml.safe_load(f)
    info = meta.get("rosbag2_bagfile_information")
    if info is None:
        fail(["no rosbag2_bagfile_information"])
    if info.get("version") != 5:
        problems.append(f"version {info.get('version')} != 5")
    if info.get("storage_identifier") != "sqlite3":
        problems.append("storage_identifier is not sqlite3")
    for key in ["duration", "starting_time", "message_count", "topics_with_message_count",
                "compression_format", "compression_mode", "relative_file_paths", "files"]:
        if key not in info:
            problems.append(f"metadata.yaml lacks {key}")
    if problems:
        fail(problems)
    meta_topics = {}
    for t in info["topics_with_message_count"]:
        tm = t["topic_metadata"]
        for key in ["name", "type", "serialization_format", "offered_qos_profiles"]:
            if key not in tm:
                problems.append(f"topic_metadata lacks {key}")
        if not isinstance(tm.get("offered_qos_profiles"), str):
            problems.append(f"{tm['name']}: offered_qos_profiles is not a string")
        elif tm["offered_qos_profiles"]:
            for q in yaml.safe_load(tm["offered_qos_profiles"]):
                for key in ["history", "depth", "reliability", "durability", "deadline",
                            "lifespan", "liveliness", "liveliness_lease_duration",
                            "avoid_ros_namespace_conventions"]:
                    if key not in q:
                        problems.append(f"{tm['name']}: QoS profile lacks {key}")
                if q.get("reliability") not in (1, 2) or q.get("durability") not in (1, 2):
                    problems.append(f"{tm['name']}: bad reliability/durability {q}")
        if "/msg/" not in tm["type"]:
            problems.append(f"{tm['name']}: type {tm['type']} is not ROS style pkg/msg/Type")
        meta_topics[tm["name"]] = t["message_count"]
    counts = {}
    total = 0
    t_min, t_max = None, None
    file_infos = {f["path"]: f for f in info["files"]}
    for rel in info["relative_file_paths"]:
        path = os.path.join(bag, rel)
        if not os.path.exists(path):
            problems.append(f"{rel} missing")
            continue
        db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        for t in ["schema", "metadata", "topics", "messages", "message_definitions"]:
            if t not in tables:
                problems.append(f"{rel}: no table {t}")
        if problems:
            continue
        (version,) = db.execute("SELECT schema_version FROM schema").fetchone()
        if version != 3:
            problems.append(f"{rel}: schema_version {version} != 3")
        if columns(db, "topics") != ["id", "name", "type", "serialization_format",
                                     "offered_qos_profiles"]:
            problems.append(f"{rel}: topics columns {columns(db, 'topics')}")
        if columns(db, "messages") != ["id", "topic_id", "timestamp", "data"]:
            problems.append(f"{rel}: messages columns {columns(db, 'messages')}")
        if columns(db, "metadata") != ["id", "metadata_version", "metadata"]:
            problems.append(f"{rel}: metadata columns {columns(db, 'metadata')}")
        if columns(db, "message_definitions") != ["id", "topic_type", "encoding",
                                                  "encoded_message_definition",
                                                  "type_description_hash"]:
            problems.append(f"{rel}: message_definitions columns")
        idx = db.execute("SELECT sql FROM sqlite_master WHERE type='index' AND "
                         "name='timestamp_idx'").fetchone()
        if idx is None or "timestamp" not in idx[0]:
            problems.append(f"{rel}: no timestamp_idx on messages(timestamp)")
        types = {r[0] for r in db.execute("SELECT type FROM topics")}
        defs = {r[0]: r for r in db.execute(
            "SELECT topic_type, encoding, encoded_message_definition, type_description_hash "
            "FROM message_definitions")}
        for t in types:
            if t not in defs:
                problems.append(f"{rel}: no message definition of {t}")
            elif defs[t][1] != "ros2idl" or f"IDL: {t}" not in defs[t][2] or not defs[t][3]:
                problems.append(f"{rel}: bad message definition of {t}")
        n_file = 0
        for name, ts, data in db.execute(
                "SELECT topics.name, timestamp, data FROM messages JOIN topics ON "
                "messages.topic_id = topics.id ORDER BY timestamp"):
            counts[name] = counts.get(name, 0) + 1
            n_file += 1
            t_min = ts if t_min is None else min(t_min, ts)
            t_max = ts if t_max is None else max(t_max, ts)
            if bytes(data[:2]) not in (b"\x00\x01", b"\x00\x00") or len(data) < 4:
                problems.append(f"{rel}: message of {name} without a CDR header")
                break
        total += n_file
        if rel in file_infos and file_infos[rel]["message_count"] != n_file:
            problems.append(f"{rel}: metadata says {file_infos[rel]['message_count']}, "
                            f"the file has {n_file}")
        db.close()
    if total != info["message_count"]:
        problems.append(f"message_count {info['message_count']} != {total} in the files")
    for name, n in counts.items():
        if meta_topics.get(name) != n:
            problems.append(f"{name}: metadata count {meta_topics.get(name)} != {n}")
    for name, n in expect.items():
        if counts.get(name, 0) != n:
            problems.append(f"{name}: {counts.get(name, 0)} messages, expected {n}")
    if t_min is not None:
        if info["starting_time"]["nanoseconds_since_epoch"] != t_min:
            problems.append("starting_time is not the first timestamp")
        if info["duration"]["nanoseconds"] != t_max - t_min:
            problems.append("duration is not last - first")
    if problems:
        fail(problems)
    print(f"OK {total} messages, {len(counts)} topics, "
          f"{len(info['relative_file_paths'])} files")


if __name__ == "__main__":
    main()
