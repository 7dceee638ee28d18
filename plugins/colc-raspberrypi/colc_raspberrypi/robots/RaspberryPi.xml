<?xml version="1.0" encoding="UTF-8"?>
<!--
  A Raspberry Pi robot (any current Pi, Pi 5 included) programmed in Python 3 with
  gpiozero, as Raspberry Pi OS ships it (python3-gpiozero, python3-paho-mqtt): two
  DC motors behind an H-bridge motor driver (an L298N or kin: a PWM enable pin and
  two direction pins per motor), an HC-SR04 ultrasonic distance sensor and, when
  wired, a bumper switch; MQTT over paho.

  Pins are BCM numbers (GPIO17 is 17), as gpiozero takes them. Devices are opened on
  first use, so a program needs only what it drives. Every configuration of this
  kind assigns the pins and calibration constants named below.
-->
<robot-kind name="RaspberryPi" target="python_pi">
  <doc>Raspberry Pi robot (Python 3, gpiozero) with two PWM-driven DC motors, an HC-SR04 ultrasonic sensor and an optional bumper</doc>
  <import>errno</import>
  <import>select</import>
  <import>socket</import>
  <import>ssl</import>
  <import>sys</import>
  <import names="deque">collections</import>
  <import names="monotonic, sleep">time</import>
  <import names="uniform">random</import>
  <import names="perf_counter">time</import>
  <import names="Button, DigitalOutputDevice, InputDevice, PWMOutputDevice">gpiozero</import>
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
  <setting name="LEFT_MOTOR_ENABLE_PIN" min="0" max="27"><doc>a BCM GPIO number of the 40-pin header</doc></setting>
  <setting name="RIGHT_MOTOR_ENABLE_PIN" min="0" max="27"/>
  <setting name="LEFT_MOTOR_FORWARD_PIN" min="0" max="27"/>
  <setting name="LEFT_MOTOR_BACKWARD_PIN" min="0" max="27"/>
  <setting name="RIGHT_MOTOR_FORWARD_PIN" min="0" max="27"/>
  <setting name="RIGHT_MOTOR_BACKWARD_PIN" min="0" max="27"/>
  <setting name="ULTRASONIC_TRIGGER_PIN" min="0" max="27"/>
  <setting name="ULTRASONIC_ECHO_PIN" min="0" max="27"/>
  <setting name="BUMPER_PIN" min="0" max="27"/>
  <setting name="PWM_FREQUENCY_HZ" min="1" max="100000"><doc>the motors' PWM frequency</doc></setting>
  <setting name="DRIVE_SPEED_PERCENT" min="1" max="100"><doc>motor speed when driving, in percent of the most</doc></setting>
  <setting name="TURN_MS_PER_DEGREE" min="1" max="100"/>
  <setting name="SEEING_DISTANCE_CM" min="1" max="400"/>
  <setting name="ULTRASONIC_MAX_CM" min="2" max="400"><doc>the HC-SR04 measures 2 to 400 cm</doc></setting>
  <setting name="SPEED_OF_SOUND_CM_S" min="30000" max="40000"/>
  <setting name="FIRST_ECHO_WAIT_MS" min="0" max="100"/>
  <setting name="ECHO_TIMEOUT_MS" min="1" max="1000"/>
  <setting name="MQTT_QUEUE_LIMIT" min="1" max="10000"><doc>messages held each way: received, and waiting for the connection</doc></setting>
  <setting name="MQTT_PAYLOAD_LIMIT" min="1" max="268435455"><doc>characters in a message; MQTT allows up to 268435455 bytes</doc></setting>
  <setting name="MQTT_MAX_BACKOFF_S" min="1" max="3600"><doc>the longest wait before connecting again</doc></setting>
  <setting name="MQTT_CONNECT_TIMEOUT_S" min="1" max="600"/>

  <globals><![CDATA[
    # Devices, opened on first use; sensor values as of the last ReadSensors().
    _wheels = None
    _ranger = None
    _bumper = None
    touched = False
    distance_cm = ULTRASONIC_MAX_CM
  ]]></globals>

  <!-- the ranger pings from the start and waits a moment for its first echo, so
       the first ReadSensors() has one when something is near (an echo takes
       0.45 ms + 58 us a cm: FIRST_ECHO_WAIT_MS 3 hears up to 43 cm); farther
       objects are heard about 15 ms later, until then it reads nothing -->
  <setup><![CDATA[
    ranger().settle(FIRST_ECHO_WAIT_MS)
  ]]></setup>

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
            if _wheels is not None:
                _wheels.stop()


    if __name__ == "__main__":
        main()
  ]]></main>

  <!-- a fault (docs/language.md#division-by-zero): stop the wheels before colc reports it on stderr -->
  <fault><![CDATA[
    if _wheels is not None:
        _wheels.stop()
  ]]></fault>

  <helper name="wheels"><![CDATA[
    class HBridgeMotor(object):
        """One DC motor on a channel of an H-bridge driver: the duty cycle on the
        enable pin sets its speed, the two direction pins which way it turns (both
        low: it runs free; both high with enable on: it brakes)."""

        def __init__(self, enable, forward, backward):
            self.enable = PWMOutputDevice(enable, frequency=PWM_FREQUENCY_HZ)
            self.forward = DigitalOutputDevice(forward)
            self.backward = DigitalOutputDevice(backward)

        def run(self, percent):
            # direction first, then the duty cycle: the motor never starts the wrong way
            share = max(-100, min(100, percent)) / 100.0
            self.forward.value = share > 0
            self.backward.value = share < 0
            self.enable.value = abs(share)

        def stop(self):
            self.enable.value = 0
            self.forward.off()
            self.backward.off()

        def brake(self):
            self.forward.on()
            self.backward.on()
            self.enable.value = 1


    class Wheels(object):
        def __init__(self):
            self.left = HBridgeMotor(LEFT_MOTOR_ENABLE_PIN, LEFT_MOTOR_FORWARD_PIN,
                                     LEFT_MOTOR_BACKWARD_PIN)
            self.right = HBridgeMotor(RIGHT_MOTOR_ENABLE_PIN, RIGHT_MOTOR_FORWARD_PIN,
                                      RIGHT_MOTOR_BACKWARD_PIN)

        def run(self, left_percent, right_percent):
            self.left.run(left_percent)
            self.right.run(right_percent)

        def stop(self):
            self.left.stop()
            self.right.stop()

        def brake(self):
            self.left.brake()
            self.right.brake()


    def wheels():
        global _wheels
        if _wheels is None:
            _wheels = Wheels()
        return _wheels
  ]]></helper>

  <helper name="ranger"><![CDATA[
    class EchoRanger(object):
        """The HC-SR04: a 10 us pulse on the trigger pin sends a ping, and the echo
        pin stays high as long as the sound took there and back. It pings all the
        time, the next ping as soon as an echo ends, and the echo pin's edge
        callbacks (gpiozero runs them on its own thread, with the edges' own
        timestamps) keep the last distance heard: a read never waits for an echo,
        so ReadSensors() takes no time of its own, as on the other robots, and its
        value is at most one round trip (15 ms at ULTRASONIC_MAX_CM) old."""

        def __init__(self):
            self.trigger = DigitalOutputDevice(ULTRASONIC_TRIGGER_PIN)
            self.echo = InputDevice(ULTRASONIC_ECHO_PIN)
            self.rose = None
            self.centimetres = None
            self.sent = 0.0
            self.silent = False
            self.echo.pin.edges = "both"
            self.echo.pin.when_changed = self.changed
            self.ping()

        def settle(self, ms):
            """Wait up to ms for the first echo to end."""
            end = monotonic() + ms / 1000.0
            while self.centimetres is None and monotonic() < end:
                sleep(0.0002)

        def ping(self):
            self.rose = None
            self.sent = monotonic()
            self.trigger.on()
            sleep(0.00001)
            self.trigger.off()

        def changed(self, ticks, high):
            if high:
                self.rose = ticks
                return
            if self.rose is None:
                return                      # an echo whose start was missed
            seconds = self.echo.pin_factory.ticks_diff(ticks, self.rose)
            self.centimetres = min(seconds * SPEED_OF_SOUND_CM_S / 2.0, ULTRASONIC_MAX_CM)
            self.silent = False
            self.ping()

        def distance(self):
            # no echo for far longer than the sensor's longest (38 ms): ping again
            if monotonic() - self.sent > ECHO_TIMEOUT_MS / 1000.0:
                if not self.silent:
                    self.silent = True
                    sys.stderr.write("colc: no echo from the ultrasonic sensor (trigger "
                                     "GPIO%d, echo GPIO%d): check its wiring and its 5 V "
                                     "supply\n" % (ULTRASONIC_TRIGGER_PIN, ULTRASONIC_ECHO_PIN))
                    sys.stderr.flush()
                self.centimetres = None
                self.ping()
            if self.centimetres is None:
                return ULTRASONIC_MAX_CM
            return self.centimetres


    def ranger():
        global _ranger
        if _ranger is None:
            _ranger = EchoRanger()
        return _ranger
  ]]></helper>

  <helper name="bumper"><![CDATA[
    def bumper_pressed():
        # BUMPER_PIN -1: this robot has no bumper, nothing ever touches
        global _bumper
        if BUMPER_PIN < 0:
            return False
        if _bumper is None:
            _bumper = Button(BUMPER_PIN, pull_up=True)
        return _bumper.is_pressed
  ]]></helper>

  <helper name="drive"><![CDATA[
    def drive(left_percent, right_percent, ms):
        # The call lasts ms from its start (docs/language.md#time): a few pin writes
        # start and stop the motors, each some microseconds, so the wait is what is
        # left of ms once they have started.
        end = monotonic() + ms / 1000.0
        if ms <= 0:
            return
        motors = wheels()
        motors.run(left_percent, right_percent)
        wait_until(end)
        motors.stop()
  ]]></helper>

  <helper name="turn_time"><![CDATA[
    def turn_time(degrees):
        # docs/language.md#integers-wrap: the product of two ints wraps to 32 bits
        # here as on the Shield-Bot (whose C++ ints do), so a turn by a huge angle
        # lasts as long, or does nothing, on every robot
        return (degrees * TURN_MS_PER_DEGREE + 0x80000000) % 0x100000000 - 0x80000000
  ]]></helper>

  <metamethod name="ReadSensors">
    <doc>Read the bumper and the ultrasonic sensor; Touching(), Seeing() and Distance() report what was read here.</doc>
    <body><![CDATA[
      global touched, distance_cm
      touched = bumper_pressed()
      distance_cm = ranger().distance()
    ]]></body>
  </metamethod>

  <metamethod name="Touching" returns="boolean">
    <doc>True when the bumper was pressed at the last ReadSensors() (always false without one: BUMPER_PIN -1).</doc>
    <body>return touched</body>
  </metamethod>

  <metamethod name="Seeing" returns="boolean">
    <doc>True when the ultrasonic sensor saw an object closer than SEEING_DISTANCE_CM at the last ReadSensors().</doc>
    <body>return distance_cm &lt; SEEING_DISTANCE_CM</body>
  </metamethod>

  <metamethod name="Distance" returns="int">
    <doc>Distance in centimetres to the nearest object (at most ULTRASONIC_MAX_CM), as of the last ReadSensors().</doc>
    <body>return int(round(distance_cm))</body>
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
          wheels().brake()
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
    <doc>Print a line of text on the Pi's console (stdout).</doc>
    <param name="text" type="string"/>
    <body>print(text, flush=True)</body>
  </metamethod>

  <!-- transport actions (the <world> below, docs/robots.md "Actions for planning"):
       the same actions as the Shield-Bot's and the EV3's, so a script's goals plan
       the same way for the Pi -->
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
      # a second forward, looking at the bumper every 20 ms: a bump means the way
      # is blocked, so back off and report the failure
      end = monotonic() + 1.0
      wheels().run(DRIVE_SPEED_PERCENT, DRIVE_SPEED_PERCENT)
      while monotonic() < end:
          if bumper_pressed():
              wheels().stop()
              drive(-DRIVE_SPEED_PERCENT, -DRIVE_SPEED_PERCENT, 300)
              return False
          wait_until(min(monotonic() + 0.02, end))
      wheels().stop()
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
      wheels().stop()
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
      wheels().stop()
      wait_until(monotonic() + 0.2)
    ]]></body>
  </metamethod>

  <!-- Goals and tasks: the facts the transport actions above speak about -->
  <world>
    <fact name="at" args="room" of="robot"><doc>the robot is in this room</doc></fact>
    <fact name="path" args="room room" of="robot"><doc>the robot can drive from the first room to the second</doc></fact>
    <fact name="carrying" args="item" of="robot"><doc>the robot carries this item</doc></fact>
    <fact name="placed" args="item room"><doc>the item lies in the room</doc></fact>
    <fact name="free" of="robot"><doc>the robot carries nothing</doc></fact>
  </world>

  <!-- colc sim (docs/simulator.md): the program runs on gpiozero's mock pins; the
       bumper is a pin, the ultrasonic sensor echoes its trigger, and the duty cycles
       and direction pins of the motor driver turn the wheels. -->
  <simulation>
    <pin-input name="bumper" pin="BUMPER_PIN" active="low"/>
    <echo-distance-input name="distance_cm" trigger="ULTRASONIC_TRIGGER_PIN" echo="ULTRASONIC_ECHO_PIN" default="255">
      <shared name="obstacle" when-true="10" when-false="255"/>
    </echo-distance-input>
    <pwm-wheel side="left" enable="LEFT_MOTOR_ENABLE_PIN" forward-pin="LEFT_MOTOR_FORWARD_PIN" backward-pin="LEFT_MOTOR_BACKWARD_PIN"/>
    <pwm-wheel side="right" enable="RIGHT_MOTOR_ENABLE_PIN" forward-pin="RIGHT_MOTOR_FORWARD_PIN" backward-pin="RIGHT_MOTOR_BACKWARD_PIN"/>
  </simulation>
</robot-kind>
