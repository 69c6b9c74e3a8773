"""ROS 2 params files (``--ros-args --params-file FILE``), read as rcl reads them, for what rcl does not say:
which file a refused value came from (``source``, named in the node's FATAL line) and a file's layout checked
before any node starts (``load``, the launcher's ``params_file:=``). The layout: node name -> ``ros__parameters``
-> parameters, a nested mapping being a dotted name (``gains: {linear: {wheel: 0.03}}`` is
``gains.linear.wheel``); a node name may be ``/**`` (every node), ``/**/name`` (that name in any namespace),
``/ns/name`` or ``name`` (in the root namespace), ``*`` standing for one name part. No rclpy here.
"""
import re

import yaml


ROS_PARAMETERS = 'ros__parameters'


class ParamsFileError(ValueError):
    pass


def paths(argv):
    """The params files named in ``argv``'s ROS arguments, in order (later ones win, as in rcl)."""
    found, ros = [], False
    for i, word in enumerate(argv):
        if word == '--ros-args':
            ros = True
        elif word == '--':
            ros = False
        elif ros and word == '--params-file' and i + 1 < len(argv):
            found.append(argv[i + 1])
    return found


def _flat(values, prefix, path, node):
    flat = {}
    for name, value in values.items():
        if not isinstance(name, str):
            raise ParamsFileError('%s: %s: parameter name %r is not text' % (path, node, name))
        full = prefix + name
        if isinstance(value, dict):
            flat.update(_flat(value, full + '.', path, node))
            continue
        if isinstance(value, list) and len({type(v) for v in value}) > 1:   # rcl refuses [1, 2.5], [1, a]
            raise ParamsFileError('%s: %s: %s: a list of one type, got %r' % (path, node, full, value))
        flat[full] = value
    return flat


def load(path):
    """node name -> {parameter name: value}, or a ParamsFileError naming the file and what is wrong."""
    try:
        with open(path) as stream:
            document = yaml.safe_load(stream)
    except OSError as error:
        raise ParamsFileError('%s: cannot read it: %s' % (path, error.strerror))
    except yaml.YAMLError as error:
        raise ParamsFileError('%s: not YAML: %s' % (path, ' '.join(str(error).split())))
    if not isinstance(document, dict):
        raise ParamsFileError('%s: expected node names at the top, each with %s:' % (path, ROS_PARAMETERS))
    nodes = {}
    for node, section in document.items():
        if not isinstance(section, dict) or set(section) != {ROS_PARAMETERS} or not isinstance(
                section[ROS_PARAMETERS], dict):
            raise ParamsFileError('%s: %s: expected "%s:" and the parameters under it' % (path, node, ROS_PARAMETERS))
        nodes[str(node)] = _flat(section[ROS_PARAMETERS], '', path, node)
    return nodes


def _pattern(key):
    if key == '/**':
        return re.compile(r'^/.*$')
    key = key if key.startswith('/') else '/' + key
    parts = [r'(/[^/]+)*' if part == '**' else '/' + re.escape(part).replace(r'\*', '[^/]*')
             for part in key.strip('/').split('/')]
    return re.compile('^%s$' % ''.join(parts))


def matches(key, node_fqn):
    return bool(_pattern(key).match(node_fqn))


def source(argv, node_fqn, name):
    """The last params file of ``argv`` that sets ``name`` for the node ``node_fqn``, or None."""
    found = None
    for path in paths(argv):
        try:
            nodes = load(path)
        except ParamsFileError:
            continue
        if any(matches(key, node_fqn) and name in values for key, values in nodes.items()):
            found = path
    return found
