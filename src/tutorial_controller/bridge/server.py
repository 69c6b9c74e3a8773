"""The Foxglove WebSocket server of a bridge (pure: foxglove-sdk, no middleware).

``FoxgloveServer`` starts foxglove-sdk's server on ``bind``:``port`` (ClientPublish and, with gains,
Parameters capabilities; the middleware's message encoding and ``json`` accepted from clients) in a
context of its own. Its side of the middleware hands it messages (``channel(...)`` once per topic, then
``log``: the serialized bytes go out as they came, with their ROS time); what a client publishes is decoded
(``json`` here, the middleware's encoding by ``decoders``), checked (``client_publish.ClientTopics``) and
only then handed to ``publish(values)``; a refusal goes back as an error status naming the reason. Gains:
``gains`` has ``current()`` (name -> value, the server's) and ``set(name, value)`` (blocking: the server's
answer); a value the spec refuses is not sent.
"""
import threading

import foxglove
from foxglove.websocket import Capability, ServerListener

from tutorial_controller.bridge import client_publish
from tutorial_controller.bridge.gains import checked_gain
from tutorial_controller.dashboard.validation import InputError


class Listener(ServerListener):
    """foxglove-sdk's ``ServerListener``: client channels, their messages, the parameters."""

    def __init__(self, bridge):
        self.bridge = bridge
        self.client_channels = {}   # (client id, channel id) -> ClientChannel
        self.lock = threading.Lock()

    def on_client_advertise(self, client, channel):
        problem = self.bridge.topics.advertise_problem(channel.topic, channel.schema_name)
        if problem:
            self.bridge.refuse(problem)
            return
        with self.lock:
            self.client_channels[(client.id, channel.id)] = channel

    def on_client_unadvertise(self, client, client_channel_id):
        with self.lock:
            self.client_channels.pop((client.id, client_channel_id), None)

    def on_message_data(self, client, client_channel_id, data):
        with self.lock:
            channel = self.client_channels.get((client.id, client_channel_id))
        if channel is None:
            self.bridge.refuse('message on a channel this bridge did not accept (%d)' % client_channel_id)
            return
        self.bridge.from_client(channel, data)

    def on_get_parameters(self, client, param_names, request_id=None):
        return self.bridge.parameters(param_names)

    def on_set_parameters(self, client, parameters, request_id=None):
        return self.bridge.set_parameters(parameters)


class FoxgloveServer(object):
    def __init__(self, name, bind, port, topics, publish, encoding, decoders, gains=None, log_line=print):
        self.topics, self._publish, self._decoders = topics, publish, dict(decoders, json=client_publish.json_fields)
        self.gains, self.log_line = gains, log_line
        self.context = foxglove.Context()
        self._channels = {}
        self.accepted = 0
        self.refused = 0
        capabilities = [Capability.ClientPublish] + ([Capability.Parameters] if gains is not None else [])
        self.listener = Listener(self)
        self.server = foxglove.start_server(name=name, host=bind, port=port, capabilities=capabilities,
                                            server_listener=self.listener, supported_encodings=[encoding, 'json'],
                                            context=self.context)
        self.port = self.server.port

    # --- the middleware's messages ------------------------------------------------------------------
    def channel(self, topic, schema_name, schema_encoding, schema_text, message_encoding):
        schema = foxglove.Schema(name=schema_name, encoding=schema_encoding, data=schema_text.encode('utf-8'))
        self._channels[topic] = foxglove.Channel(topic, schema=schema, message_encoding=message_encoding,
                                                 context=self.context)

    def log(self, topic, data, stamp_ns):
        self._channels[topic].log(bytes(data), log_time=int(stamp_ns))

    # --- a client's messages ------------------------------------------------------------------------
    def from_client(self, channel, data):
        decode = self._decoders.get(channel.encoding)
        try:
            if decode is None:
                raise InputError('%s: encoding %r not taken (only %s)' % (channel.topic, channel.encoding,
                                                                           ', '.join(sorted(self._decoders))))
            values = self.topics.checked(decode(data))
        except InputError as error:
            self.refuse(str(error))
            return
        self.accepted += 1
        self._publish(values)

    def refuse(self, text):
        self.refused += 1
        self.log_line('refused: %s' % text)
        self.server.publish_status(text, foxglove.StatusLevel.Error)

    # --- parameters ---------------------------------------------------------------------------------
    def _parameter_list(self, names=None):
        current = self.gains.current() if self.gains is not None else {}
        return [foxglove.Parameter(name, value=float(value), type=foxglove.ParameterType.Float64)
                for name, value in sorted(current.items()) if not names or name in names]

    def parameters(self, names):
        return self._parameter_list(names)

    def set_parameters(self, parameters):
        if self.gains is not None:
            for parameter in parameters:
                try:
                    value = checked_gain(parameter.name, parameter.get_value())
                    text = self.gains.set(parameter.name, value)
                except InputError as error:
                    self.refuse(str(error))
                    continue
                if text:
                    self.refuse(text)
        return self._parameter_list()

    def publish_gains(self):
        """The gains to subscribed clients (after the server reported a change)."""
        self.server.publish_parameter_values(self._parameter_list())

    def stop(self):
        self.server.stop()
