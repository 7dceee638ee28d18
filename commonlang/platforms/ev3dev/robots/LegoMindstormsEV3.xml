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
  <import>errno</import>
  <import>select</import>
  <import>socket</import>
  <import>ssl</import>
  <import>sys</import>
  <import names="deque">collections</import>
  <import names="monotonic, sleep">time</import>
  <import names="uniform">random</import>
  <import names="perf_counter">time</import>
  <import names="MoveTank, SpeedPercent">ev3dev2.motor</import>
  <import names="ColorSensor, GyroSensor, TouchSensor, UltrasonicSensor">ev3dev2.sensor.lego</import>
  <import as="mqtt">paho.mqtt.client</import>

  <parameter name="MQTT_HOST" required="true"><doc>MQTT broker host name or address</doc></parameter>
  <parameter name="MQTT_PORT" type="int" default="1883"><doc>MQTT broker port</doc></parameter>
  <parameter name="MQTT_CLIENT_ID"><doc>MQTT client id (empty: the broker picks one)</doc></parameter>
  <parameter name="MQTT_USERNAME"><doc>MQTT user name (empty: anonymous)</doc></parameter>
  <parameter name="MQTT_PASSWORD"><doc>MQTT password</doc></parameter>
  <parameter name="MQTT_TLS" type="boolean" default="false"><doc>TLS to the broker (also: MQTT_HOST=mqtts://host)</doc></parameter>
  <parameter name="MQTT_CA_FILE"><doc>the certificate authorities to trust, a PEM file (empty: the system's)</doc></parameter>
  <parameter name="MQTT_CERT_FILE"><doc>the robot's client certificate, a PEM file (empty: none)</doc></parameter>
  <parameter name="MQTT_KEY_FILE"><doc>the client certificate's private key, a PEM file</doc></parameter>
  <parameter name="MQTT_TLS_INSECURE" type="boolean" default="false"><doc>skip every check of the broker's certificate (self-signed test brokers only)</doc></parameter>

  <!-- What a configuration assigns. -->
  <setting name="LEFT_MOTOR_PORT" type="string" one-of="outA outB outC outD"><doc>an output port of the brick</doc></setting>
  <setting name="RIGHT_MOTOR_PORT" type="string" one-of="outA outB outC outD"/>
  <setting name="TOUCH_PORT" type="string" one-of="in1 in2 in3 in4"><doc>an input port of the brick</doc></setting>
  <setting name="ULTRASONIC_PORT" type="string" one-of="in1 in2 in3 in4"/>
  <setting name="GYRO_PORT" type="string" one-of="in1 in2 in3 in4"/>
  <setting name="COLOR_PORT" type="string" one-of="in1 in2 in3 in4"/>
  <setting name="DRIVE_SPEED_PERCENT" min="1" max="100"><doc>motor speed when driving, in percent of the most</doc></setting>
  <setting name="TURN_MS_PER_DEGREE" min="1" max="100"/>
  <setting name="SEEING_DISTANCE_CM" min="1" max="255"><doc>how near an object is seen (the sensor reads up to 255 cm)</doc></setting>
  <setting name="MQTT_QUEUE_LIMIT" min="1" max="10000"><doc>messages held each way: received, and waiting for the connection</doc></setting>
  <setting name="MQTT_PAYLOAD_LIMIT" min="1" max="268435455"><doc>characters in a message; MQTT allows up to 268435455 bytes</doc></setting>
  <setting name="MQTT_MAX_BACKOFF_S" min="1" max="3600"><doc>the longest wait before connecting again</doc></setting>
  <setting name="MQTT_CONNECT_TIMEOUT_S" min="1" max="600"/>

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
                service()     # the service layer between passes (docs/runtime.md)
        except KeyboardInterrupt:
            pass
        finally:
            # never leave the motors running when the program ends
            if _tank is not None:
                _tank.off()


    if __name__ == "__main__":
        main()
  ]]></main>

  <!-- a fault (docs/language.md#division-by-zero): stop the wheels before colc reports it on stderr -->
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
    # The shortest times tank().on() and tank().off() have taken (None: not yet).
    _on_s = _off_s = None


    def drive(left_percent, right_percent, ms):
        # The call lasts ms from its start (docs/language.md#time). Starting and
        # stopping the motors take time too (a few sysfs writes each), so it sleeps
        # only what is left of ms after tank().on(), less what tank().off() takes
        # (the first time: what on() took). A drive too short to start and stop
        # the motors in leaves them stopped and only waits.
        global _on_s, _off_s
        end = monotonic() + ms / 1000.0
        if ms <= 0:
            return
        motors = tank()
        if _off_s is not None and ms / 1000.0 < _on_s + _off_s:
            wait_until(end)
            return
        starting = monotonic()
        motors.on(SpeedPercent(left_percent), SpeedPercent(right_percent))
        took = monotonic() - starting
        _on_s = took if _on_s is None else min(_on_s, took)
        wait_until(end - (_on_s if _off_s is None else _off_s))
        stopping = monotonic()
        motors.off()
        took = monotonic() - stopping
        _off_s = took if _off_s is None else min(_off_s, took)
  ]]></helper>

  <helper name="turn_time"><![CDATA[
    def turn_time(degrees):
        # docs/language.md#integers-wrap: the product of two ints wraps to 32 bits
        # here as on the Shield-Bot (whose C++ ints do), so a turn by a huge angle
        # lasts as long, or does nothing, on every robot
        return (degrees * TURN_MS_PER_DEGREE + 0x80000000) % 0x100000000 - 0x80000000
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
      end = monotonic() + time / 1000.0
      if time > 0:
          tank().off(brake=True)
          wait_until(end)
    ]]></body>
  </metamethod>

  <metamethod name="Delay">
    <doc>Wait time milliseconds, leaving the motors as they are.</doc>
    <param name="time" type="int"/>
    <body><![CDATA[
      if time > 0:
          wait_until(monotonic() + time / 1000.0)
    ]]></body>
  </metamethod>

  <metamethod name="StartConnection">
    <doc>Connect to the MQTT broker when not connected (subscribing again to every topic) and handle network traffic; call it on every loop.</doc>
    <body>mqtt_link().service()</body>
  </metamethod>

  <metamethod name="Subscribe">
    <doc>Receive the messages published on topic (MQTT wildcards allowed); subscribing twice is harmless.</doc>
    <param name="topic" type="string" role="mqtt-filter"/>
    <body>mqtt_link().subscribe(topic)</body>
  </metamethod>

  <metamethod name="Publish">
    <doc>Publish message on topic (kept until the connection is up when it is not).</doc>
    <param name="topic" type="string" role="mqtt-topic"/>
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

  <!-- transport actions (the <world> below): a plan is a row of these calls -->
  <metamethod name="GoTo" returns="boolean">
    <doc>Drive from room origin to room destination (a leg of a second); false when a bump on the way blocked it.</doc>
    <param name="origin" type="int" object="room"/>
    <param name="destination" type="int" object="room"/>
    <action cost="2" can-fail="true">
      <pre>at(origin)</pre>
      <pre>path(origin, destination)</pre>
      <add>at(destination)</add>
      <del>at(origin)</del>
      <!-- a blocked way is believed blocked for 20 s: planned around, then tried again -->
      <on-failure forget-after="20s"><del>path(origin, destination)</del></on-failure>
    </action>
    <body><![CDATA[
      # a second forward, looking at the touch sensor every 20 ms: a bump means
      # the way is blocked, so back off and report the failure
      end = monotonic() + 1.0
      tank().on(SpeedPercent(DRIVE_SPEED_PERCENT), SpeedPercent(DRIVE_SPEED_PERCENT))
      while monotonic() < end:
          if sensor(TouchSensor, TOUCH_PORT).is_pressed:
              drive(-DRIVE_SPEED_PERCENT, -DRIVE_SPEED_PERCENT, 300)
              return False
          wait_until(min(monotonic() + 0.02, end))
      tank().off(brake=True)
      return True
    ]]></body>
  </metamethod>

  <metamethod name="PickUp">
    <doc>Pick item up from the floor of room.</doc>
    <param name="item" type="int" object="item"/>
    <param name="room" type="int" object="room"/>
    <action>
      <pre>at(room)</pre>
      <pre>placed(item, room)</pre>
      <pre>free()</pre>
      <add>carrying(item)</add>
      <del>placed(item, room)</del>
      <del>free()</del>
    </action>
    <body><![CDATA[
      tank().off(brake=True)
      wait_until(monotonic() + 0.2)
    ]]></body>
  </metamethod>

  <metamethod name="PutDown">
    <doc>Put the carried item down in room.</doc>
    <param name="item" type="int" object="item"/>
    <param name="room" type="int" object="room"/>
    <action>
      <pre>at(room)</pre>
      <pre>carrying(item)</pre>
      <add>placed(item, room)</add>
      <add>free()</add>
      <del>carrying(item)</del>
    </action>
    <body><![CDATA[
      tank().off(brake=True)
      wait_until(monotonic() + 0.2)
    ]]></body>
  </metamethod>

  <!-- Goals and tasks (docs/robots.md, "Actions for planning"): the facts the
       transport actions above speak about. A script declares the rooms and items
       and which of these facts hold at the start; `achieve` plans with GoTo,
       PickUp and PutDown. -->
  <world>
    <fact name="at" args="room" of="robot"><doc>the robot is in this room</doc></fact>
    <fact name="path" args="room room" of="robot"><doc>the robot can drive from the first room to the second</doc></fact>
    <fact name="carrying" args="item" of="robot"><doc>the robot carries this item</doc></fact>
    <fact name="placed" args="item room"><doc>the item lies in the room</doc></fact>
    <fact name="free" of="robot"><doc>the robot carries nothing</doc></fact>
  </world>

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
