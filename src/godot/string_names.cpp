#include "string_names.h"

using namespace godot;

AxisStringNames* AxisStringNames::singleton = nullptr;

void AxisStringNames::create() {
    if (singleton == nullptr) {
        singleton = new AxisStringNames();
    }
}

void AxisStringNames::destroy() {
    delete singleton;
    singleton = nullptr;
}
