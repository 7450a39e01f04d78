#pragma once
// Cooperative interruption: SIGINT/SIGTERM set a flag that long loops poll, so that a run stops
// between steps, unwinds, and its temporary output is removed (nothing half written is left).
namespace porepack::common {

/// Installs handlers for SIGINT and SIGTERM that request interruption.
void install_interrupt_handlers();

/// True once SIGINT or SIGTERM was received.
bool interrupt_requested() noexcept;

/// Throws common::Interrupted if interruption was requested.
void throw_if_interrupted();

}  // namespace porepack::common
