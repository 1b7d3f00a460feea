"""``playful ros list`` (the nodes, topics and services of a ROS 2 system over rmw_zenoh, from
their liveliness tokens) and the ``--ros`` options of ``playful run`` (docs/ros.md)."""

from __future__ import annotations

import functools
import json
import sys

import click

from .common import EXIT_FAILED, EXIT_OK, EXIT_USAGE, guarded

RUN_OPTION_KEYS = ("node", "namespace", "domain", "distro", "subscribe", "publish", "msg-paths")


def run_ros_options(fn):
    """The ROS options of ``playful run``, handed to the command as one ``ros`` dict (None
    without ``--ros``; keys as in ``[tool.playful.ros]``, None or () for an option not given)."""

    @click.option("--ros", "ros_node_on", is_flag=True,
                  help="Join a ROS 2 system as a node over rmw_zenoh (needs the `ros` extra; docs/ros.md).")
    @click.option("--ros-node", metavar="NAME", default=None, help="The node's name [default: playful].")
    @click.option("--ros-namespace", metavar="NS", default=None, help="The node's namespace [default: none].")
    @click.option("--ros-domain", metavar="N", default=None,
                  help="The ROS domain [default: ROS_DOMAIN_ID, else 0].")
    @click.option("--ros-distro", metavar="NAME", default=None,
                  help="The distribution whose message definitions are used: humble, iron, jazzy, kilted [default: jazzy].")
    @click.option("--ros-msg-path", "ros_msg_path", multiple=True, metavar="DIR",
                  help="A folder of custom .msg/.srv definitions (<pkg>/msg/<Name>.msg below it; repeatable).")
    @click.option("--ros-subscribe", multiple=True, metavar="TOPIC:TYPE:SCHEME[:IDFIELD]",
                  help="Push each message on TOPIC into memory as SCHEME, its id the field IDFIELD "
                       "(a dotted path; default: the topic's name) (repeatable).")
    @click.option("--ros-publish", multiple=True, metavar="SCHEME:TOPIC:TYPE",
                  help="Publish each push of SCHEME on TOPIC as TYPE (repeatable).")
    @functools.wraps(fn)
    def wrapper(*args, ros_node_on, ros_node, ros_namespace, ros_domain, ros_distro, ros_msg_path,
                ros_subscribe, ros_publish, **kwargs):
        given = ros_node or ros_namespace or ros_domain or ros_distro or ros_msg_path or ros_subscribe or ros_publish
        if given and not ros_node_on:
            raise click.UsageError("the --ros-* options need --ros")
        kwargs["ros"] = None if not ros_node_on else {
            "node": ros_node, "namespace": ros_namespace, "domain": ros_domain, "distro": ros_distro,
            "subscribe": tuple(ros_subscribe), "publish": tuple(ros_publish), "msg-paths": tuple(ros_msg_path)}
        return fn(*args, **kwargs)

    return wrapper


ROS_HELP = """A ROS 2 system over rmw_zenoh, seen without ROS (docs/ros.md).

\b
Examples:
  playful ros list                                   # beside rmw_zenohd on this machine
  playful ros list --connect tcp/192.168.1.5:7447 --domain 3
"""


@click.group("ros", help=ROS_HELP)
def ros_group() -> None:
    pass


LIST_HELP = """List the nodes, topics and services a ROS 2 system over rmw_zenoh has, from their
liveliness tokens: topics as `ros2 topic list -t` prints them (NAME [TYPE]).
"""


@ros_group.command("list", help=LIST_HELP)
@click.option("--connect", "--zenoh-connect", "connect", multiple=True, metavar="ENDPOINT",
              help="A zenoh router or peer to connect to (repeatable) [default: tcp/localhost:7447].")
@click.option("--listen", "--zenoh-listen", "listen", multiple=True, metavar="ENDPOINT",
              help="Listen for peers (repeatable).")
@click.option("--domain", "--ros-domain", "domain", metavar="N", default=None,
              help="The ROS domain [default: ROS_DOMAIN_ID, else 0].")
@click.option("--zenoh-config", "config", type=click.Path(dir_okay=False), default=None, metavar="FILE.json5",
              help="A zenoh configuration file.")
@click.option("--json", "as_json", is_flag=True, help="One JSON document: nodes, topics, services.")
@click.option("--wait", type=click.FloatRange(0.1, 60), default=2.0, show_default=True, metavar="SECONDS",
              help="How long to wait for the tokens.")
@guarded
def list_command(connect, listen, domain, config, as_json, wait) -> None:
    from playful.remote.closing import CLOSE_SECONDS, close_within
    from playful.remote.session import RemoteError, open_session
    from playful.ros import missing_dependency
    from playful.ros.graph import graph_of
    from playful.ros.settings import DEFAULT_CONNECT, RosSettingsError, domain_of

    problem = missing_dependency("playful ros")
    if problem is not None:
        click.echo(f"playful ros: {problem}", err=True)
        sys.exit(EXIT_FAILED)
    try:
        number = domain_of(domain)
    except RosSettingsError as exc:
        click.echo(f"playful ros: {exc}", err=True)
        sys.exit(EXIT_USAGE)
    try:
        session = open_session(tuple(listen), tuple(connect) or (() if listen else DEFAULT_CONNECT), config)
    except RemoteError as exc:
        click.echo(f"playful ros: {exc}", err=True)
        sys.exit(EXIT_USAGE if exc.usage else EXIT_FAILED)
    try:
        graph = graph_of(session, number, wait)
    finally:
        close_within(session.close, CLOSE_SECONDS)
    if as_json:
        click.echo(json.dumps(graph.to_json(), indent=2))
    else:
        click.echo(graph.text(), nl=False)
    sys.exit(EXIT_OK)
