# The generated controller of examples/hardware/network.yaml on a microcontroller, next to the
# reference firmware. `make` builds both images from a generated folder:
#
#   build/onboard.elf   Cortex-M4F, QEMU's mps2-an386 board (arm-none-eabi-gcc, newlib nano)
#   build/onboard_host  the same code on this computer, its serial link a pseudo-terminal
#
# CONTROLLER is the folder of `ib2c generate ../hardware/network.yaml --lang cpp -o DIR`
# (`make controller` writes it with the ib2c on PATH).

CONTROLLER ?= build/controller
BUILD ?= build
FIRMWARE ?= ../../firmware
# the board's memory map and bare startup code, shared with the emulated benchmarks
LINKER_SCRIPT ?= ../../bench/embedded/mps2_an386.ld
STARTUP ?= ../../bench/embedded/cortex_m_startup.c
IB2C ?= ib2c

ARM_CPU = -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
WARNINGS = -Wall -Wextra -Werror
ARM_FLAGS = -Os $(WARNINGS) -Wdouble-promotion -ffunction-sections -fdata-sections
# the controller's float build: no double, no heap, no exceptions (docs/generated-code.md)
CONTROLLER_FLAGS = -std=c++17 -fno-exceptions -fno-rtti -ffp-contract=off -DIB2C_WITH_FLOAT \
  -DIB2C_NO_DOUBLE -I$(CONTROLLER) -I$(CONTROLLER)/include
C_FLAGS = -std=c99 -I. -I$(FIRMWARE) -I$(CONTROLLER)
C_SOURCES = onboard.c plant.c sonar_cruise_binding.c $(FIRMWARE)/ib2c_firmware.c
# every generated source: the double C ABI and the CSV main compile to nothing in a float build
CONTROLLER_SOURCES = $(wildcard $(CONTROLLER)/*.cpp)

.PHONY: all cortex-m host controller clean
all: cortex-m host
cortex-m: $(BUILD)/onboard.elf
host: $(BUILD)/onboard_host

controller:
	$(IB2C) generate ../hardware/network.yaml --lang cpp -o $(CONTROLLER)

$(BUILD)/arm $(BUILD)/native:
	mkdir -p $@

$(BUILD)/onboard.elf: $(C_SOURCES) port_mps2.c $(STARTUP) $(CONTROLLER_SOURCES) | $(BUILD)/arm
	for source in $(CONTROLLER_SOURCES); do \
	  arm-none-eabi-g++ $(ARM_CPU) $(ARM_FLAGS) $(CONTROLLER_FLAGS) -c $$source \
	    -o $(BUILD)/arm/$$(basename $$source).o || exit 1; done
	for source in $(C_SOURCES) port_mps2.c $(STARTUP); do \
	  arm-none-eabi-gcc $(ARM_CPU) $(ARM_FLAGS) $(C_FLAGS) -c $$source \
	    -o $(BUILD)/arm/$$(basename $$source).o || exit 1; done
	arm-none-eabi-g++ $(ARM_CPU) -nostartfiles --specs=nano.specs --specs=nosys.specs \
	  -Wl,--gc-sections -T$(LINKER_SCRIPT) $(BUILD)/arm/*.o -lm -o $@

$(BUILD)/onboard_host: $(C_SOURCES) port_host.c $(CONTROLLER_SOURCES) | $(BUILD)/native
	for source in $(CONTROLLER_SOURCES); do \
	  $(CXX) -O2 $(WARNINGS) $(CONTROLLER_FLAGS) -c $$source \
	    -o $(BUILD)/native/$$(basename $$source).o || exit 1; done
	for source in $(C_SOURCES) port_host.c; do \
	  $(CC) -O2 $(WARNINGS) $(C_FLAGS) -c $$source \
	    -o $(BUILD)/native/$$(basename $$source).o || exit 1; done
	$(CXX) $(BUILD)/native/*.o -lm -o $@

clean:
	rm -rf $(BUILD)
