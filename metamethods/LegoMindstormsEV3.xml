<?xml version="1.0" encoding="UTF-8"?>
<!--
  LEGO Mindstorms EV3 running ev3dev, programmed with python-ev3dev2.

  The generated program runs on the brick's own Python (3.5 on ev3dev-stretch),
  so the code here uses nothing newer. Devices are opened on first use, so a
  program needs only the sensors it reads. Every configuration of this kind
  assigns the ports and calibration constants named below.
-->
<robot-kind name="LegoMindstormsEV3" target="python_ev3">
  <doc>LEGO Mindstorms EV3 brick (ev3dev, python-ev3dev2) with two large motors and touch, ultrasonic, gyro and colour sensors</doc>
  <import>sys</import>
  <import names="deque">collections</import>
  <import names="monotonic, sleep">time</import>
  <import names="MoveTank, SpeedPercent">ev3dev2.motor</import>
  <import names="ColorSensor, GyroSensor, TouchSensor, UltrasonicSensor">ev3dev2.sensor.lego</import>
  <import as="mqtt">paho.mqtt.client</import>

  <parameter name="MQTT_HOST" required="true"><doc>MQTT broker host name or address</doc></parameter>
  <parameter name="MQTT_PORT" type="int" default="1883"><doc>MQTT broker port</doc></parameter>
  <parameter name="MQTT_CLIENT_ID"><doc>MQTT client id (empty: the broker picks one)</doc></parameter>
  <parameter name="MQTT_USERNAME"><doc>MQTT user name (empty: anonymous)</doc></parameter>
  <parameter name="MQTT_PASSWORD"><doc>MQTT password</doc></parameter>

  <globals><![CDATA[
    # Devices, opened on first use; sensor values as of the last ReadSensors().
    _tank = None
    _devices = {}
    touched = False
    distance_cm = 255
  ]]></globals>

  <main><![CDATA[
    def main():
        setup()
        try:
            while True:
                loop()
        except KeyboardInterrupt:
            pass
        finally:
            # never leave the motors running when the program ends
            if _tank is not None:
                _tank.off()


    if __name__ == "__main__":
        main()
  ]]></main>

  <!-- a fault (LANGUAGE.md §4): stop the wheels before colc reports it on stderr -->
  <fault><![CDATA[
    if _tank is not None:
        _tank.off()
  ]]></fault>

  <helper name="tank"><![CDATA[
    def tank():
        global _tank
        if _tank is None:
            _tank = MoveTank(LEFT_MOTOR_PORT, RIGHT_MOTOR_PORT)
        return _tank
  ]]></helper>

  <helper name="sensor"><![CDATA[
    def sensor(kind, port):
        if port not in _devices:
            _devices[port] = kind(port)
        return _devices[port]
  ]]></helper>

  <helper name="drive"><![CDATA[
    def drive(left_percent, right_percent, ms):
        tank().on(SpeedPercent(left_percent), SpeedPercent(right_percent))
        sleep(ms / 1000.0)
        tank().off()
  ]]></helper>

  <helper name="turn_time"><![CDATA[
    def turn_time(degrees):
        return degrees * TURN_MS_PER_DEGREE
  ]]></helper>

  <helper name="mqtt_link"><![CDATA[
    class MqttLink(object):
        """The robot's connection to its MQTT broker.

        Works with paho-mqtt 1.x (what pip gives the brick's Python 3.5) and 2.x.
        Messages on subscribed topics wait in a queue of MQTT_QUEUE_LIMIT; when it
        is full the oldest is dropped. Payloads over MQTT_PAYLOAD_LIMIT bytes and
        messages on topics the robot did not subscribe to are ignored. What the
        robot publishes while not connected waits too (up to MQTT_QUEUE_LIMIT, the
        oldest dropped first) and is sent once the connection is up.
        """

        def __init__(self):
            self.client = None
            self.connected = False
            self.topics = []
            self.queue = deque(maxlen=MQTT_QUEUE_LIMIT)
            self.outbox = deque(maxlen=MQTT_QUEUE_LIMIT)
            self.retry_at = 0.0
            self.backoff = 1.0
            self.said = set()

        def note(self, text):
            # one line on stderr per distinct problem, so a loop does not flood it
            if text not in self.said:
                self.said.add(text)
                sys.stderr.write("colc: MQTT: %s\n" % text)
                sys.stderr.flush()

        def make_client(self):
            try:
                client = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2, client_id=MQTT_CLIENT_ID)
            except AttributeError:
                client = mqtt.Client(client_id=MQTT_CLIENT_ID)
            if MQTT_USERNAME:
                client.username_pw_set(MQTT_USERNAME, MQTT_PASSWORD or None)
            client.on_connect = self.on_connect
            client.on_disconnect = self.on_disconnect
            client.on_message = self.on_message
            return client

        def on_connect(self, client, userdata, flags, reason, *rest):
            if int(getattr(reason, "value", reason)) != 0:
                self.note("the broker refused the connection (%s)" % reason)
                return
            self.connected = True
            self.backoff = 1.0
            self.said = set()
            for topic in self.topics:
                client.subscribe(topic)
            while self.outbox:
                client.publish(*self.outbox.popleft())

        def on_disconnect(self, client, userdata, *rest):
            self.connected = False
            self.retry_at = monotonic() + self.backoff

        def on_message(self, client, userdata, message):
            if not any(mqtt.topic_matches_sub(t, message.topic) for t in self.topics):
                return
            if len(message.payload) > MQTT_PAYLOAD_LIMIT:
                self.note("ignored a message of %d bytes on %s (limit %d)"
                          % (len(message.payload), message.topic, MQTT_PAYLOAD_LIMIT))
                return
            self.queue.append(message.payload.decode("utf-8", "replace"))

        def service(self):
            """Connect when not connected (with backoff), then handle network traffic."""
            if not MQTT_HOST:
                self.note("no broker configured: set COLC_MQTT_HOST or build with "
                          "-D MQTT_HOST=...")
                return
            if self.client is None:
                self.client = self.make_client()
            if not self.connected and monotonic() >= self.retry_at:
                try:
                    self.client.connect(MQTT_HOST, MQTT_PORT, 30)
                except (OSError, ValueError) as exc:
                    self.retry_at = monotonic() + self.backoff
                    self.note("broker %s:%d unreachable (%s); retrying every %d s at most"
                              % (MQTT_HOST, MQTT_PORT, exc, MQTT_MAX_BACKOFF_S))
                    self.backoff = min(self.backoff * 2, MQTT_MAX_BACKOFF_S)
                    return
            self.poll()

        def poll(self):
            if self.client is not None:
                self.client.loop(0)

        def subscribe(self, topic):
            if topic not in self.topics:
                self.topics.append(topic)
                if self.connected:
                    self.client.subscribe(topic)

        def publish(self, topic, message):
            if not self.connected:
                self.outbox.append((topic, message))
                return
            self.client.publish(topic, message)
            self.poll()

        def take(self, message):
            self.poll()
            try:
                self.queue.remove(message)
            except ValueError:
                return False
            return True


    _mqtt_link = None


    def mqtt_link():
        global _mqtt_link
        if _mqtt_link is None:
            _mqtt_link = MqttLink()
        return _mqtt_link
  ]]></helper>

  <metamethod name="ReadSensors">
    <doc>Read the touch and ultrasonic sensors; Touching*() and Seeing*() report what was read here.</doc>
    <body><![CDATA[
      global touched, distance_cm
      touched = sensor(TouchSensor, TOUCH_PORT).is_pressed
      distance_cm = sensor(UltrasonicSensor, ULTRASONIC_PORT).distance_centimeters
    ]]></body>
  </metamethod>

  <metamethod name="Touching" returns="boolean">
    <doc>True when the touch sensor was pressed at the last ReadSensors().</doc>
    <body>return touched</body>
  </metamethod>

  <metamethod name="TouchingBoth" returns="boolean">
    <doc>Same as Touching(): this robot has one touch sensor across its front.</doc>
    <body>return touched</body>
  </metamethod>

  <metamethod name="TouchingLeft" returns="boolean">
    <doc>Same as Touching(): this robot has one touch sensor across its front.</doc>
    <body>return touched</body>
  </metamethod>

  <metamethod name="TouchingRight" returns="boolean">
    <doc>Same as Touching(): this robot has one touch sensor across its front.</doc>
    <body>return touched</body>
  </metamethod>

  <metamethod name="Seeing" returns="boolean">
    <doc>True when the ultrasonic sensor saw an object closer than SEEING_DISTANCE_CM at the last ReadSensors().</doc>
    <body>return distance_cm &lt; SEEING_DISTANCE_CM</body>
  </metamethod>

  <metamethod name="SeeingBoth" returns="boolean">
    <doc>Same as Seeing(): this robot has one ultrasonic sensor.</doc>
    <body>return distance_cm &lt; SEEING_DISTANCE_CM</body>
  </metamethod>

  <metamethod name="SeeingLeft" returns="boolean">
    <doc>Same as Seeing(): this robot has one ultrasonic sensor.</doc>
    <body>return distance_cm &lt; SEEING_DISTANCE_CM</body>
  </metamethod>

  <metamethod name="SeeingRight" returns="boolean">
    <doc>Same as Seeing(): this robot has one ultrasonic sensor.</doc>
    <body>return distance_cm &lt; SEEING_DISTANCE_CM</body>
  </metamethod>

  <metamethod name="Distance" returns="int">
    <doc>Distance in centimetres to the nearest object, as of the last ReadSensors().</doc>
    <body>return int(distance_cm)</body>
  </metamethod>

  <metamethod name="Heading" returns="int">
    <doc>Gyro angle in degrees since the program started (clockwise is positive).</doc>
    <body>return sensor(GyroSensor, GYRO_PORT).angle</body>
  </metamethod>

  <metamethod name="Brightness" returns="int">
    <doc>Reflected light intensity seen by the colour sensor, 0 to 100.</doc>
    <body>return sensor(ColorSensor, COLOR_PORT).reflected_light_intensity</body>
  </metamethod>

  <metamethod name="MoveForward">
    <doc>Drive forward for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body>drive(DRIVE_SPEED_PERCENT, DRIVE_SPEED_PERCENT, time)</body>
  </metamethod>

  <metamethod name="MoveBackward">
    <doc>Drive backward for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body>drive(-DRIVE_SPEED_PERCENT, -DRIVE_SPEED_PERCENT, time)</body>
  </metamethod>

  <metamethod name="TurnLeft">
    <doc>Pivot left (counter-clockwise) on the spot by about degrees degrees.</doc>
    <param name="degrees" type="int"/>
    <body>drive(-DRIVE_SPEED_PERCENT, DRIVE_SPEED_PERCENT, turn_time(degrees))</body>
  </metamethod>

  <metamethod name="TurnRight">
    <doc>Pivot right (clockwise) on the spot by about degrees degrees.</doc>
    <param name="degrees" type="int"/>
    <body>drive(DRIVE_SPEED_PERCENT, -DRIVE_SPEED_PERCENT, turn_time(degrees))</body>
  </metamethod>

  <metamethod name="Idle">
    <doc>Stand still, motors braked, for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body><![CDATA[
      tank().off(brake=True)
      sleep(time / 1000.0)
    ]]></body>
  </metamethod>

  <metamethod name="Delay">
    <doc>Wait time milliseconds, leaving the motors as they are.</doc>
    <param name="time" type="int"/>
    <body>sleep(time / 1000.0)</body>
  </metamethod>

  <metamethod name="StartConnection">
    <doc>Connect to the MQTT broker when not connected (subscribing again to every topic) and handle network traffic; call it on every loop.</doc>
    <body>mqtt_link().service()</body>
  </metamethod>

  <metamethod name="Subscribe">
    <doc>Receive the messages published on topic (MQTT wildcards allowed); subscribing twice is harmless.</doc>
    <param name="topic" type="string"/>
    <body>mqtt_link().subscribe(topic)</body>
  </metamethod>

  <metamethod name="Publish">
    <doc>Publish message on topic (kept until the connection is up when it is not).</doc>
    <param name="topic" type="string"/>
    <param name="message" type="string"/>
    <body>mqtt_link().publish(topic, message)</body>
  </metamethod>

  <metamethod name="ReceivedMessage" returns="boolean">
    <doc>True when message has arrived on a subscribed topic; takes exactly one such message from the queue.</doc>
    <param name="message" type="string"/>
    <body>return mqtt_link().take(message)</body>
  </metamethod>

  <metamethod name="Log">
    <doc>Print a line of text on the brick's console (stdout).</doc>
    <param name="text" type="string"/>
    <body>print(text)</body>
  </metamethod>

  <!-- colc sim (docs/simulator.md): the sensor values a scenario can set, by port
       and mode, and the motors that turn the wheels. -->
  <simulation>
    <sensor-input name="touch" port="TOUCH_PORT" driver="lego-ev3-touch" mode="TOUCH" type="boolean" default="false">
      <shared name="bumper"/>
    </sensor-input>
    <sensor-input name="distance_cm" port="ULTRASONIC_PORT" driver="lego-ev3-us" mode="US-DIST-CM" decimals="1" default="255">
      <shared name="obstacle" when-true="10" when-false="255"/>
    </sensor-input>
    <sensor-input name="gyro_angle" port="GYRO_PORT" driver="lego-ev3-gyro" mode="GYRO-ANG" default="0"/>
    <sensor-input name="gyro_rate" port="GYRO_PORT" driver="lego-ev3-gyro" mode="GYRO-RATE" default="0"/>
    <sensor-input name="reflected_light" port="COLOR_PORT" driver="lego-ev3-color" mode="COL-REFLECT" default="50"/>
    <sensor-input name="ambient_light" port="COLOR_PORT" driver="lego-ev3-color" mode="COL-AMBIENT" default="10"/>
    <sensor-input name="colour" port="COLOR_PORT" driver="lego-ev3-color" mode="COL-COLOR" type="colour" default="none"/>
    <motor-wheel side="left" port="LEFT_MOTOR_PORT" forward="1"/>
    <motor-wheel side="right" port="RIGHT_MOTOR_PORT" forward="1"/>
  </simulation>
</robot-kind>
