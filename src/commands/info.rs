//! `wgsph info`: the adapter and its limits.

use crate::gpu::GpuContext;

pub fn execute() -> anyhow::Result<()> {
    let ctx = GpuContext::new()?;
    let a = &ctx.adapter_info;
    println!("adapter   {}", a.name);
    println!("backend   {:?}", a.backend);
    println!("type      {:?}", a.device_type);
    println!("driver    {} {}", a.driver, a.driver_info);
    println!("features  {:?}", ctx.device.features());
    println!(
        "subgroups {}-{} lanes",
        a.subgroup_min_size, a.subgroup_max_size
    );
    println!(
        "density   {}",
        match crate::sim::DensityWalk::default().shared_lanes(a) {
            Some(lanes) => format!("shared walk over the cells, workgroups of {lanes} lanes"),
            None => "per-particle walk over the cells".to_string(),
        }
    );
    let l = &ctx.limits;
    println!("limits");
    println!(
        "  max_buffer_size                      {}",
        l.max_buffer_size
    );
    println!(
        "  max_storage_buffer_binding_size      {}",
        l.max_storage_buffer_binding_size
    );
    println!(
        "  max_storage_buffers_per_shader_stage {}",
        l.max_storage_buffers_per_shader_stage
    );
    println!(
        "  max_compute_workgroups_per_dimension {}",
        l.max_compute_workgroups_per_dimension
    );
    println!(
        "  max_compute_invocations_per_workgroup {}",
        l.max_compute_invocations_per_workgroup
    );
    println!(
        "  max_texture_dimension_2d             {}",
        l.max_texture_dimension_2d
    );
    Ok(())
}
