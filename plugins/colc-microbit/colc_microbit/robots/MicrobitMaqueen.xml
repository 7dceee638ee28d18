<?xml version="1.0" encoding="UTF-8"?>
<!--
  DFRobot Maqueen (Lite, ROB0148) carrying a BBC micro:bit v1, programmed in
  MicroPython 1.9 (the micro:bit's own firmware, as Debian's
  firmware-microbit-micropython ships it). The interface is DFRobot's documented
  one (the Maqueen wiki page and its MakeCode extension, pxt-maqueen):

    motor driver   I2C address 0x10; writing [0x00, direction, speed] drives the
                   left motor M1, [0x02, direction, speed] the right motor M2
                   (direction 0 forward, 1 backward; speed 0..255)
    ultrasonic     an HC-SR04 on the Maqueen's socket: trigger P1, echo P2
    line sensors   P13 (left) and P14 (right), digital
    red LEDs       P8 (left) and P12 (right)

  The Maqueen has no bumper: the configuration names the pin of a switch to
  ground (Maqueen1: button A, P5, which the micro:bit pulls up: a press or a crash
  switch wired across it reads as a touch).

  The code is MicroPython 1.9 (the language level of Python 3.4: no f-strings) and
  uses only the firmware's modules (microbit, utime, machine, radio). Every byte of
  it is in the 16 KB of RAM when it runs, so the helpers stay small.
-->
<robot-kind name="MicrobitMaqueen" target="micropython_microbit">
  <doc>DFRobot Maqueen buggy with a BBC micro:bit (MicroPython 1.9): two motors on an I2C driver, HC-SR04 ultrasonic, two line sensors, two LEDs, the 5x5 display, radio and messaging through colc bridge</doc>
  <import>microbit</import>
  <import names="sleep_ms, sleep_us, ticks_ms, ticks_us, ticks_add, ticks_diff">utime</import>
  <import names="time_pulse_us">machine</import>
  <import>radio</import>

  <!-- What a configuration assigns. -->
  <setting name="MOTOR_DRIVER_ADDRESS" min="8" max="119"><doc>the I2C address of the Maqueen's motor driver (0x10)</doc></setting>
  <setting name="BUMPER_PIN" min="0" max="20"><doc>a micro:bit pin with a switch to ground (5: button A)</doc></setting>
  <setting name="LINE_LEFT_PIN" min="0" max="20"/>
  <setting name="LINE_RIGHT_PIN" min="0" max="20"/>
  <setting name="LINE_LEVEL"><doc>what a line sensor reads over the line (0 or 1)</doc></setting>
  <setting name="LED_LEFT_PIN" min="0" max="20"/>
  <setting name="LED_RIGHT_PIN" min="0" max="20"/>
  <setting name="ULTRASONIC_TRIGGER_PIN" min="0" max="20"/>
  <setting name="ULTRASONIC_ECHO_PIN" min="0" max="20"/>
  <setting name="ULTRASONIC_RANGE_CM" min="2" max="400"><doc>the farthest a ReadSensors() listens for (beyond: 255, nothing near)</doc></setting>
  <setting name="DRIVE_SPEED" min="1" max="255"><doc>motor speed when driving, 0..255 as the driver takes it</doc></setting>
  <setting name="TURN_MS_PER_DEGREE" min="1" max="100"/>
  <setting name="SEEING_DISTANCE_CM" min="1" max="255"/>
  <setting name="RADIO_GROUP" min="0" max="255"><doc>the radio group the robot sends and listens on</doc></setting>
  <setting name="RADIO_QUEUE_LIMIT" min="1" max="64"><doc>radio messages kept until taken (the oldest go first)</doc></setting>
  <setting name="MQTT_ANSWER_MS" min="1" max="1000"><doc>how long a poll waits for colc bridge's answer</doc></setting>

  <globals><![CDATA[
    # sensor values as of the last ReadSensors()
    touched = False
    distance_cm = 255
    on_line = None
  ]]></globals>

  <main><![CDATA[
    setup()
    try:
        while True:
            loop()
    finally:
        # never leave the motors running when the program ends
        motors(0, 0)
  ]]></main>

  <!-- a fault (docs/language.md#division-by-zero): stop the wheels before colc reports it -->
  <fault><![CDATA[
    motors(0, 0)
  ]]></fault>

  <helper name="pin"><![CDATA[
    _pins = {}


    def pin(number):
        # microbit.pin0 .. pin20 by number, as a configuration names them; each
        # looked up once (building the name takes the nRF51 about half a ms)
        found = _pins.get(number)
        if found is None:
            found = _pins[number] = getattr(microbit, "pin%d" % number)
        return found
  ]]></helper>

  <helper name="motors"><![CDATA[
    def motors(left, right):
        # the Maqueen's driver: [motor register, direction, speed] at its address
        microbit.i2c.write(MOTOR_DRIVER_ADDRESS, bytes([0, 1 if left < 0 else 0, abs(left)]))
        microbit.i2c.write(MOTOR_DRIVER_ADDRESS, bytes([2, 1 if right < 0 else 0, abs(right)]))
  ]]></helper>

  <helper name="wait_until"><![CDATA[
    def wait_until(deadline):
        # until ticks_us() reaches deadline: sleep_ms sleeps the processor but ends
        # up to 2 ms late, so it sleeps the most of it and a spin the rest
        left = ticks_diff(deadline, ticks_us()) // 1000 - 2
        if left > 0:
            sleep_ms(left)
        while ticks_diff(deadline, ticks_us()) > 0:
            pass
  ]]></helper>

  <helper name="turn_time"><![CDATA[
    def turn_time(degrees):
        # docs/language.md#integers-wrap: the product of two ints wraps to 32 bits
        # here as on the Shield-Bot (whose C++ ints do), so a turn by a huge angle
        # lasts as long, or does nothing, on every robot
        return (degrees * TURN_MS_PER_DEGREE + 0x80000000) % 0x100000000 - 0x80000000
  ]]></helper>

  <helper name="drive"><![CDATA[
    _stop = [0]


    def drive(left, right, ms):
        # lasts ms from its start (docs/language.md#time): the deadline is taken
        # before the motors start, so their I2C writes are inside the time. No
        # calls of its own: the firmware's 1.8 KB stack ends a script's methods
        # three deep in a loop() when drive calls motors() to write to the driver
        # (found on the firmware in QEMU)
        if ms <= 0:
            return
        # the stop is inside the time too: the wait ends early by what the
        # shortest stop so far took (_stop[0], in us), as the EV3's drive does
        end = ticks_add(ticks_us(), ms * 1000 - _stop[0])
        microbit.i2c.write(MOTOR_DRIVER_ADDRESS, bytes([0, 1 if left < 0 else 0, abs(left)]))
        microbit.i2c.write(MOTOR_DRIVER_ADDRESS, bytes([2, 1 if right < 0 else 0, abs(right)]))
        # sleep_ms sleeps the processor but ends up to 2 ms late: it sleeps the
        # most of the time, a spin the rest
        left = ticks_diff(end, ticks_us()) // 1000 - 2
        if left > 0:
            sleep_ms(left)
        while ticks_diff(end, ticks_us()) > 0:
            pass
        left = ticks_us()
        microbit.i2c.write(MOTOR_DRIVER_ADDRESS, b"\x00\x00\x00")
        microbit.i2c.write(MOTOR_DRIVER_ADDRESS, b"\x02\x00\x00")
        left = ticks_diff(ticks_us(), left)
        if not _stop[0] or left < _stop[0]:
            _stop[0] = min(left, ms * 1000)
  ]]></helper>

  <helper name="ranging"><![CDATA[
    def ranging():
        # the distance as of the last ReadSensors(), measured at the first look
        # after it (a script that never looks does not spend the time): an HC-SR04
        # ping, a pulse on the trigger, then the echo lasts the sound's round trip
        # (58 us a cm); listening only ULTRASONIC_RANGE_CM far keeps it short when
        # nothing is near, which then reads 255
        global distance_cm
        if distance_cm is None:
            trigger = pin(ULTRASONIC_TRIGGER_PIN)
            trigger.write_digital(1)
            trigger.write_digital(0)
            echo_us = time_pulse_us(pin(ULTRASONIC_ECHO_PIN), 1, ULTRASONIC_RANGE_CM * 58)
            distance_cm = 255 if echo_us < 0 else echo_us // 58
        return distance_cm
  ]]></helper>

  <helper name="radio_inbox"><![CDATA[
    _radio_inbox = None


    def radio_inbox():
        # the radio on at first use, in the configured group; what arrived since
        global _radio_inbox
        if _radio_inbox is None:
            radio.config(group=RADIO_GROUP)
            radio.on()
            _radio_inbox = []
        while True:
            message = radio.receive()
            if message is None:
                return _radio_inbox
            if len(_radio_inbox) >= RADIO_QUEUE_LIMIT:
                _radio_inbox.pop(0)
            _radio_inbox.append(message)
  ]]></helper>

  <metamethod name="ReadSensors">
    <doc>Read the bumper, the line sensors and the ultrasonic sensor (these two at the first OnLine(), Seeing() or Distance() after it); Touching(), OnLine(), Seeing() and Distance() report what was read here.</doc>
    <body><![CDATA[
      # the bumper now; the line sensors and the distance at the first look after
      # this (each look costs the nRF51 about a millisecond: a script that does
      # not look does not spend it)
      global touched, distance_cm, on_line
      touched = pin(BUMPER_PIN).read_digital() == 0
      on_line = distance_cm = None
    ]]></body>
  </metamethod>

  <metamethod name="Touching" returns="boolean">
    <doc>True when the bumper was pressed at the last ReadSensors().</doc>
    <body>return touched</body>
  </metamethod>

  <metamethod name="OnLine" returns="boolean">
    <doc>True when a line sensor was over the line at the last ReadSensors().</doc>
    <body><![CDATA[
      global on_line
      if on_line is None:
          on_line = pin(LINE_LEFT_PIN).read_digital() == LINE_LEVEL or \
              pin(LINE_RIGHT_PIN).read_digital() == LINE_LEVEL
      return on_line
    ]]></body>
  </metamethod>

  <metamethod name="Seeing" returns="boolean">
    <doc>True when the ultrasonic sensor saw an object closer than SEEING_DISTANCE_CM at the last ReadSensors().</doc>
    <body>return ranging() &lt; SEEING_DISTANCE_CM</body>
  </metamethod>

  <metamethod name="Distance" returns="int">
    <doc>Distance in centimetres to the nearest object within ULTRASONIC_RANGE_CM (255: none), as of the last ReadSensors().</doc>
    <body>return ranging()</body>
  </metamethod>

  <metamethod name="MoveForward">
    <doc>Drive forward for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body>drive(DRIVE_SPEED, DRIVE_SPEED, time)</body>
  </metamethod>

  <metamethod name="MoveBackward">
    <doc>Drive backward for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body>drive(-DRIVE_SPEED, -DRIVE_SPEED, time)</body>
  </metamethod>

  <metamethod name="TurnLeft">
    <doc>Pivot left (counter-clockwise) on the spot by about degrees degrees.</doc>
    <param name="degrees" type="int"/>
    <body>drive(-DRIVE_SPEED, DRIVE_SPEED, turn_time(degrees))</body>
  </metamethod>

  <metamethod name="TurnRight">
    <doc>Pivot right (clockwise) on the spot by about degrees degrees.</doc>
    <param name="degrees" type="int"/>
    <body>drive(DRIVE_SPEED, -DRIVE_SPEED, turn_time(degrees))</body>
  </metamethod>

  <metamethod name="Idle">
    <doc>Stand still, motors stopped, for time milliseconds.</doc>
    <param name="time" type="int"/>
    <body><![CDATA[
      if time > 0:
          end = ticks_add(ticks_us(), time * 1000)
          motors(0, 0)
          wait_until(end)
    ]]></body>
  </metamethod>

  <metamethod name="Delay">
    <doc>Wait time milliseconds, leaving the motors as they are.</doc>
    <param name="time" type="int"/>
    <body><![CDATA[
      if time > 0:
          sleep_ms(time)
    ]]></body>
  </metamethod>

  <metamethod name="LightOn">
    <doc>Switch both red LEDs on.</doc>
    <body><![CDATA[
      pin(LED_LEFT_PIN).write_digital(1)
      pin(LED_RIGHT_PIN).write_digital(1)
    ]]></body>
  </metamethod>

  <metamethod name="LightOff">
    <doc>Switch both red LEDs off.</doc>
    <body><![CDATA[
      pin(LED_LEFT_PIN).write_digital(0)
      pin(LED_RIGHT_PIN).write_digital(0)
    ]]></body>
  </metamethod>

  <metamethod name="Show">
    <doc>Scroll text across the 5x5 display, in the background (the call takes no time).</doc>
    <param name="text" type="string"/>
    <body>microbit.display.scroll(text, wait=False)</body>
  </metamethod>

  <metamethod name="Log">
    <doc>Print a line of text on the serial line (USB; colc bridge shows it).</doc>
    <param name="text" type="string"/>
    <body>print(text)</body>
  </metamethod>

  <metamethod name="RadioSend">
    <doc>Send message by radio to every micro:bit in RADIO_GROUP (up to 250 bytes).</doc>
    <param name="message" type="string"/>
    <body><![CDATA[
      radio_inbox()
      radio.send(message)
    ]]></body>
  </metamethod>

  <metamethod name="RadioReceived" returns="boolean">
    <doc>True when message has arrived by radio; takes exactly one such message.</doc>
    <param name="message" type="string"/>
    <body><![CDATA[
      inbox = radio_inbox()
      if message in inbox:
          inbox.remove(message)
          return True
      return False
    ]]></body>
  </metamethod>

  <helper name="bridge"><![CDATA[
    # Messaging through `colc bridge` on the USB serial line, in the line protocol
    # of colc's docs/mqtt.md (the Shield-Bot's): the board polls and the bridge
    # answers one line a poll, every line "@mqtt BODY *LLCCCC" with the length and
    # CRC-16/CCITT-FALSE of BODY, so noise is dropped, never obeyed. The UART is
    # also the console: Log() lines pass the bridge by. Written as small as it
    # goes: all of it must fit the micro:bit's heap with the script. A payload's
    # escapes are undone but for a line break (\n stays as it came).
    # _state: epoch (0: no broker), message taken, when polled, and what came of a
    # line still on its way (readline gives what there is, newline or not: on a
    # busy board half a line may be all there is yet)
    _topics, _queue, _state = [], [], [0, 0, 0, b""]


    def _crc(data):
        crc = 0xFFFF
        for byte in data:
            crc ^= byte << 8
            for _ in range(8):
                crc = (crc << 1) ^ 0x1021 if crc & 0x8000 else crc << 1
        return crc & 0xFFFF


    def _send(body):
        data = bytes(body, "utf-8")      # MicroPython 1.9's str has no encode()
        print("@mqtt %s *%02X%04X" % (body, len(data), _crc(data)))


    def _escape(text, space):
        text = text.replace("\\", "\\\\").replace("@", "\\a")
        return text.replace(" ", "\\s") if space else text


    def _poll():
        # one poll, and the answer within MQTT_ANSWER_MS: "up EPOCH", "idle",
        # "down" or "msg NUMBER TOPIC PAYLOAD" (sent again until a poll takes it)
        _state[2] = ticks_ms()
        _send("poll %d %d %d" % (_state[0], _state[1], len(_topics)))
        while ticks_diff(ticks_ms(), _state[2]) < MQTT_ANSWER_MS:
            _state[3] += microbit.uart.readline() or b""
            if _state[3][-1:] != b"\n":
                sleep_ms(1)
                continue
            line, _state[3] = _state[3].rstrip(), b""
            body = line[line.rfind(b"@mqtt ") + 6:-8]
            if b"@mqtt " in line and line[-6:] == b"%02X%04X" % (len(body), _crc(body)):
                words = str(body, "utf-8").split(" ", 1)  # no str.partition here
                verb, rest = words[0], words[-1]
                if verb == "up":
                    _state[:2] = [int(rest), 0]
                    for topic in _topics:
                        _send("sub " + _escape(topic, True))
                elif verb == "down":
                    _state[0] = 0
                elif verb == "msg" and int(rest.split(" ")[0]) != _state[1]:
                    _state[1] = int(rest.split(" ")[0])
                    if len(_queue) < 8:             # a full queue drops the newest
                        _queue.append(rest.split(" ", 2)[2].replace("\\a", "@")
                                      .replace("\\\\", "\\"))
                return
            sleep_ms(1)
  ]]></helper>

  <metamethod name="StartConnection">
    <doc>Ask colc bridge for its state and one incoming message (once a second while it has no broker); call it on every loop.</doc>
    <body><![CDATA[
      if _state[0] or ticks_diff(ticks_ms(), _state[2]) >= 1000:
          _poll()
    ]]></body>
  </metamethod>

  <metamethod name="Subscribe">
    <doc>Receive the messages published on topic (subscribing twice is harmless).</doc>
    <param name="topic" type="string" role="mqtt-filter"/>
    <body><![CDATA[
      if topic not in _topics:
          _topics.append(topic)
          if _state[0]:
              _send("sub " + _escape(topic, True))
    ]]></body>
  </metamethod>

  <metamethod name="Publish">
    <doc>Publish message on topic through colc bridge (which keeps it while the broker is away).</doc>
    <param name="topic" type="string" role="mqtt-topic"/>
    <param name="message" type="string"/>
    <body>_send("pub " + _escape(topic, True) + " " + _escape(message, False))</body>
  </metamethod>

  <metamethod name="ReceivedMessage" returns="boolean">
    <doc>True when message has arrived on a subscribed topic; takes exactly one such message from the queue.</doc>
    <param name="message" type="string"/>
    <body><![CDATA[
      if message in _queue:
          _queue.remove(message)
          return True
      return False
    ]]></body>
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
      <on-failure forget-after="20s"><del>path(origin, destination)</del></on-failure>
    </action>
    <body><![CDATA[
      # a second forward, looking at the bumper every 20 ms: a bump means the way
      # is blocked, so back off and report the failure
      end = ticks_add(ticks_ms(), 1000)
      motors(DRIVE_SPEED, DRIVE_SPEED)
      while ticks_diff(end, ticks_ms()) > 0:
          if pin(BUMPER_PIN).read_digital() == 0:
              drive(-DRIVE_SPEED, -DRIVE_SPEED, 300)
              return False
          sleep_ms(min(20, max(0, ticks_diff(end, ticks_ms()))))
      motors(0, 0)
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
      motors(0, 0)
      sleep_ms(200)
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
      motors(0, 0)
      sleep_ms(200)
    ]]></body>
  </metamethod>

  <world>
    <fact name="at" args="room" of="robot"><doc>the robot is in this room</doc></fact>
    <fact name="path" args="room room" of="robot"><doc>the robot can drive from the first room to the second</doc></fact>
    <fact name="carrying" args="item" of="robot"><doc>the robot carries this item</doc></fact>
    <fact name="placed" args="item room"><doc>the item lies in the room</doc></fact>
    <fact name="free" of="robot"><doc>the robot carries nothing</doc></fact>
  </world>

  <!-- colc sim: the bumper and line sensors are pins, the ultrasonic sensor an
       echo; the wheels are the motor driver's two motors, by the register that
       drives each (no pins: the simulator reads the driver's I2C writes, the
       one part QEMU lacks) -->
  <simulation>
    <pin-input name="bumper" pin="BUMPER_PIN" active="low"/>
    <pin-input name="line_left" pin="LINE_LEFT_PIN" active="low"><shared name="line"/></pin-input>
    <pin-input name="line_right" pin="LINE_RIGHT_PIN" active="low"><shared name="line"/></pin-input>
    <echo-distance-input name="distance_cm" trigger="ULTRASONIC_TRIGGER_PIN" echo="ULTRASONIC_ECHO_PIN" default="255">
      <shared name="obstacle" when-true="10" when-false="255"/>
    </echo-distance-input>
    <pwm-wheel side="left" channel="0"/>
    <pwm-wheel side="right" channel="2"/>
  </simulation>
</robot-kind>
